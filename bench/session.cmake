# Session benchmark: whole teach sessions of every profile, simulated/wall and the settings' effect.
add_executable(session_bench ${CMAKE_CURRENT_LIST_DIR}/session_bench.cpp)
target_link_libraries(session_bench PRIVATE ersa_operator)
