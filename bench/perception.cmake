# Perception benchmark (included by bench/CMakeLists.txt, which the lead owns).
add_executable(perception_bench ${CMAKE_CURRENT_LIST_DIR}/perception_bench.cpp)
target_link_libraries(perception_bench PRIVATE ersa_perception ersa_render benchmark::benchmark)
