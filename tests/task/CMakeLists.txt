# The task above the world: the arrival schedule and the attendant run by a TaskRun.
add_executable(test_task_arrivals test_arrivals.cpp)
target_include_directories(test_task_arrivals PRIVATE ${CMAKE_SOURCE_DIR}/tests/world)  # cell_helpers.hpp
target_link_libraries(test_task_arrivals PRIVATE ersa_task ersa_world GTest::gtest_main)
gtest_discover_tests(test_task_arrivals DISCOVERY_TIMEOUT 60)

add_executable(test_task_alloc test_task_alloc.cpp)
target_include_directories(test_task_alloc PRIVATE ${CMAKE_SOURCE_DIR}/tests/world)
target_link_libraries(test_task_alloc PRIVATE ersa_task ersa_world GTest::gtest_main)
gtest_discover_tests(test_task_alloc DISCOVERY_TIMEOUT 60)

# The scenario file: the cell's fixtures, the task's roles, arrivals and attendant.
add_executable(test_task_scenario test_scenario.cpp)
target_link_libraries(test_task_scenario PRIVATE ersa_task ersa_world GTest::gtest_main)
gtest_discover_tests(test_task_scenario DISCOVERY_TIMEOUT 60)

# A task that exists only in files written by the test (fixtures, classes, roles from the
# registered kinds, plan): the expert teaches it and the program gets every object right; its
# file mistakes are refused with file, line and field. ~2 min CPU; the wall TIMEOUT a far guard.
ersa_test_seconds(researcher_task_cpu_s 900)
ersa_test_seconds(researcher_task_wall_s 2400)
add_test(NAME task.researcher_written COMMAND ${CMAKE_SOURCE_DIR}/tests/support/cpu_budget.py ${researcher_task_cpu_s} --
         ${CMAKE_CURRENT_SOURCE_DIR}/researcher_task_test.sh $<TARGET_FILE:ersa>)
set_tests_properties(task.researcher_written PROPERTIES LABELS operator_acceptance TIMEOUT ${researcher_task_wall_s}
                     ENVIRONMENT "ERSA_DATA_DIR=${CMAKE_BINARY_DIR}/share/ersa;LP_NUM_THREADS=1")

# The shipped tasks besides dip-or-place: reference program, expert with ten seeds (reference
# structure, every object correct), typical and novice sessions. ~4 min CPU.
ersa_test_seconds(shipped_tasks_cpu_s 1500)
ersa_test_seconds(shipped_tasks_wall_s 3600)
add_test(NAME task.shipped_tasks COMMAND ${CMAKE_SOURCE_DIR}/tests/support/cpu_budget.py ${shipped_tasks_cpu_s} --
         /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/shipped_tasks_test.py $<TARGET_FILE:ersa> ${CMAKE_SOURCE_DIR})
set_tests_properties(task.shipped_tasks PROPERTIES LABELS operator_acceptance TIMEOUT ${shipped_tasks_wall_s}
                     ENVIRONMENT "ERSA_DATA_DIR=${CMAKE_BINARY_DIR}/share/ersa;LP_NUM_THREADS=1")
