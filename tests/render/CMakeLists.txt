add_executable(render_tests
  camera_test.cpp
  render_test.cpp
  depth_model_test.cpp
  depth_noise_statistics_test.cpp
  back_face_culling_test.cpp
  image_compare_test.cpp
  frame_io_test.cpp
  mesh_loader_test.cpp)
target_link_libraries(render_tests PRIVATE ersa_render GTest::gtest_main opencv_imgcodecs opencv_imgproc)
target_compile_definitions(render_tests PRIVATE
  ERSA_TEST_OUTPUT_DIR="${CMAKE_BINARY_DIR}/test-output/render"
  ERSA_RENDER_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden")
gtest_discover_tests(render_tests DISCOVERY_TIMEOUT 60 TEST_PREFIX "render.")
