# `ersa lab` and `ersa questionnaire` (docs/lab.md): questionnaire scoring against hand-computed
# values, the protocol file, the lab session driven by messages, the CLI's errors.
ersa_test_seconds(timeout_300 300)
add_executable(lab_tests test_questionnaire.cpp)
target_link_libraries(lab_tests PRIVATE ersa_lab GTest::gtest_main)
gtest_discover_tests(lab_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${timeout_300})
add_test(NAME lab_questionnaire_cli
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/questionnaire_cli_test.sh $<TARGET_FILE:ersa> ${CMAKE_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR}/tests/lab/questionnaire_cli_out)
set_tests_properties(lab_questionnaire_cli PROPERTIES TIMEOUT ${timeout_300})
