# Renderer benchmark (included by bench/CMakeLists.txt).
add_executable(render_bench ${CMAKE_CURRENT_LIST_DIR}/render_bench.cpp)
target_link_libraries(render_bench PRIVATE ersa_render benchmark::benchmark)

# The study cell's own frames (wrist RGB-D with noise, study keyframe, perceive()).
if(TARGET ersa_cell)
  add_executable(cell_frame_bench ${CMAKE_CURRENT_LIST_DIR}/cell_frame_bench.cpp)
  target_link_libraries(cell_frame_bench PRIVATE ersa_cell ersa_task)
endif()
