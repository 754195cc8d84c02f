# World benchmark (plain program printing its figures). Included by bench/CMakeLists.txt.
add_executable(world_bench ${CMAKE_CURRENT_LIST_DIR}/world_bench.cpp)
target_link_libraries(world_bench PRIVATE ersa_world ersa_task)

# Grasp benchmark: seeded grasps of both classes, held without slip, under any physics settings.
add_executable(grasp_bench ${CMAKE_CURRENT_LIST_DIR}/grasp_bench.cpp)
target_link_libraries(grasp_bench PRIVATE ersa_world ersa_task)
