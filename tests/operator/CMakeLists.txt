add_executable(operator_tests test_hand_gestures.cpp test_teach_replay.cpp)
target_link_libraries(operator_tests PRIVATE ersa_operator GTest::gtest_main)
gtest_discover_tests(operator_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# Whole teach sessions (tens of seconds each): issue 6's acceptance on a few seeds.
add_executable(operator_acceptance_tests test_teach_acceptance.cpp)
target_link_libraries(operator_acceptance_tests PRIVATE ersa_operator ersa_study GTest::gtest_main)
gtest_discover_tests(operator_acceptance_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 LABELS operator_acceptance)
