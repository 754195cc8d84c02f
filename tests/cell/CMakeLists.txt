# The cell glue: render scene, cameras, golden images (tests/golden), perception in the world,
# and the `ersa snapshot` command.
ersa_test_seconds(timeout_120 120)
add_executable(cell_tests world_scene_test.cpp golden_test.cpp perception_test.cpp motion_record_test.cpp)
target_link_libraries(cell_tests PRIVATE ersa_cell ersa_task GTest::gtest_main opencv_imgcodecs opencv_imgproc)
target_compile_definitions(cell_tests PRIVATE
  ERSA_TEST_OUTPUT_DIR="${CMAKE_BINARY_DIR}/test-output/cell"
  ERSA_GOLDEN_DIR="${CMAKE_SOURCE_DIR}/tests/golden")
# llvmpipe's thread count fixed for reproducible pixels (docs/rendering.md).
gtest_discover_tests(cell_tests DISCOVERY_TIMEOUT 60 TEST_PREFIX "cell." PROPERTIES ENVIRONMENT "LP_NUM_THREADS=2")

add_test(NAME cell.snapshot_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/snapshot_cli_test.sh $<TARGET_FILE:ersa> ${CMAKE_SOURCE_DIR})
set_tests_properties(cell.snapshot_cli PROPERTIES ENVIRONMENT "LP_NUM_THREADS=2" TIMEOUT ${timeout_120})

# No allocation per frame: its own binary, for the counting operator new.
add_executable(cell_frame_alloc_tests frame_alloc_test.cpp)
target_link_libraries(cell_frame_alloc_tests PRIVATE ersa_cell ersa_task GTest::gtest_main)
gtest_discover_tests(cell_frame_alloc_tests DISCOVERY_TIMEOUT 60 TEST_PREFIX "cell." PROPERTIES ENVIRONMENT "LP_NUM_THREADS=1")
