# Gesture recognizer benchmark (included by bench/CMakeLists.txt). Uses the test-support
# trajectory generator from tests/ersa.
add_executable(gesture_bench ${CMAKE_SOURCE_DIR}/bench/gesture_bench.cpp
                             ${CMAKE_SOURCE_DIR}/tests/ersa/gesture_generator.cpp)
target_include_directories(gesture_bench PRIVATE ${CMAKE_SOURCE_DIR}/tests/ersa)
target_link_libraries(gesture_bench PRIVATE ersa_core)
