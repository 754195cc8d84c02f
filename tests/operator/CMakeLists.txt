ersa_test_seconds(timeout_600 600)
ersa_test_seconds(timeout_900 900)
add_executable(operator_tests test_hand_gestures.cpp test_teach_replay.cpp test_plan_places.cpp test_diagnosis.cpp
               test_arrival_rectangle.cpp)
target_link_libraries(operator_tests PRIVATE ersa_operator GTest::gtest_main)
gtest_discover_tests(operator_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${timeout_600})

# Whole teach sessions (tens of seconds each): the operator's acceptance on a few seeds.
add_executable(operator_acceptance_tests test_teach_acceptance.cpp)
target_link_libraries(operator_acceptance_tests PRIVATE ersa_operator ersa_study GTest::gtest_main)
gtest_discover_tests(operator_acceptance_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${timeout_900} LABELS operator_acceptance)

# The shipped plan teaches moved layouts (two whole sessions + runs, ~1 min CPU).
add_executable(operator_layout_tests test_teach_layouts.cpp)
target_link_libraries(operator_layout_tests PRIVATE ersa_operator GTest::gtest_main)
if(TARGET ersa_study)
  target_link_libraries(operator_layout_tests PRIVATE ersa_study)
  target_compile_definitions(operator_layout_tests PRIVATE ERSA_HAVE_STUDY=1)
endif()
gtest_discover_tests(operator_layout_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${timeout_900} LABELS operator_acceptance ENVIRONMENT LP_NUM_THREADS=1)

# Repairs after a failed final test run (two whole sessions, ~1-2 min CPU).
add_executable(operator_repair_tests test_teach_repair.cpp)
target_link_libraries(operator_repair_tests PRIVATE ersa_operator GTest::gtest_main)
gtest_discover_tests(operator_repair_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${timeout_900} LABELS operator_acceptance ENVIRONMENT LP_NUM_THREADS=1)

# Loops demonstrated twice and rolled (two whole sessions + two runs, ~1 min CPU).
if(TARGET ersa_study)
  add_executable(operator_loop_tests test_teach_loops.cpp)
  target_link_libraries(operator_loop_tests PRIVATE ersa_operator ersa_study GTest::gtest_main)
  gtest_discover_tests(operator_loop_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${timeout_900} LABELS operator_acceptance ENVIRONMENT LP_NUM_THREADS=1)
endif()

# Gestures in place of buttons (system.interface): two whole sessions + one run, ~1 min CPU.
if(TARGET ersa_study)
  add_executable(operator_interface_tests test_teach_interface.cpp)
  target_link_libraries(operator_interface_tests PRIVATE ersa_operator ersa_study GTest::gtest_main)
  gtest_discover_tests(operator_interface_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${timeout_900} LABELS operator_acceptance ENVIRONMENT LP_NUM_THREADS=1)
endif()

# Cases taught with objects of their class whatever arrives (two whole sessions, ~30 s CPU).
add_executable(operator_arrival_tests test_teach_arrivals.cpp)
target_link_libraries(operator_arrival_tests PRIVATE ersa_operator GTest::gtest_main)
gtest_discover_tests(operator_arrival_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${timeout_900} LABELS operator_acceptance ENVIRONMENT LP_NUM_THREADS=1)
