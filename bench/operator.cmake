# Operator benchmark: wall time of one expert teach session and its ratio to simulated time.
# Included by bench/CMakeLists.txt (owned by the lead) when it includes bench/<part>.cmake files.
add_executable(operator_bench ${CMAKE_CURRENT_LIST_DIR}/operator_bench.cpp)
target_link_libraries(operator_bench PRIVATE ersa_operator)
