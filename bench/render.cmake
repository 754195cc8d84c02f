# Renderer benchmark (included by bench/CMakeLists.txt, which the lead owns).
add_executable(render_bench ${CMAKE_CURRENT_LIST_DIR}/render_bench.cpp)
target_link_libraries(render_bench PRIVATE ersa_render benchmark::benchmark)
