add_executable(perception_tests detector_test.cpp)
target_link_libraries(perception_tests PRIVATE ersa_perception ersa_render GTest::gtest_main opencv_imgproc)
target_compile_definitions(perception_tests PRIVATE ERSA_TEST_OUTPUT_DIR="${CMAKE_BINARY_DIR}/test-output/perception")
gtest_discover_tests(perception_tests DISCOVERY_TIMEOUT 60 TEST_PREFIX "perception.")
