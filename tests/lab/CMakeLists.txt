# `ersa lab` and `ersa questionnaire` (docs/lab.md): questionnaire scoring against hand-computed
# values, the protocol file, the lab session driven by messages, the CLI's errors.
ersa_test_seconds(timeout_300 300)
add_executable(lab_tests test_questionnaire.cpp test_lab_session.cpp)
target_link_libraries(lab_tests PRIVATE ersa_lab GTest::gtest_main)
target_compile_definitions(lab_tests PRIVATE ERSA_TEST_OUTPUT_DIR="${CMAKE_BINARY_DIR}/test-output/lab")
gtest_discover_tests(lab_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${timeout_300} ENVIRONMENT "LP_NUM_THREADS=1")
add_test(NAME lab_questionnaire_cli
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/questionnaire_cli_test.sh $<TARGET_FILE:ersa> ${CMAKE_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR}/tests/lab/questionnaire_cli_out)
set_tests_properties(lab_questionnaire_cli PROPERTIES TIMEOUT ${timeout_300})
# ersa lab's own page messages: the checked-in schema is what the declarations generate.
add_test(NAME lab_messages_schema
         COMMAND /bin/sh -c "\"$1\" config --schema lab-messages | diff -u \"$2/docs/schemas/lab-messages.schema.json\" - && echo 'ok   docs/schemas/lab-messages.schema.json is what the declarations generate'"
                 sh $<TARGET_FILE:ersa> ${CMAKE_SOURCE_DIR})
set_tests_properties(lab_messages_schema PROPERTIES TIMEOUT ${timeout_300})
# A whole study in the browser: a scripted participant and researcher against the real ersa lab
# (minutes: the task is taught at the wall clock's pace, then scored on the test schedule).
ersa_test_seconds(timeout_2400 2400)
set(_node_dir ${CMAKE_BINARY_DIR}/tests/train/node)
add_test(NAME lab_browser
         COMMAND ${ERSA_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser_lab_test.mjs
                 --ersa $<TARGET_FILE:ersa> --node-modules ${_node_dir}/node_modules --chromium /usr/bin/chromium
                 --protocol ${CMAKE_SOURCE_DIR}/scenarios/lab/dip_or_place.yaml
                 --schema ${CMAKE_SOURCE_DIR}/docs/schemas/page-messages.schema.json
                 --lab-schema ${CMAKE_SOURCE_DIR}/docs/schemas/lab-messages.schema.json
                 --src ${CMAKE_SOURCE_DIR} --work ${CMAKE_BINARY_DIR}/tests/lab/browser_lab_out)
set_tests_properties(lab_browser PROPERTIES FIXTURES_REQUIRED train_node TIMEOUT ${timeout_2400} RUN_SERIAL TRUE ENVIRONMENT "LP_NUM_THREADS=1")
# The report with a real study beside a simulated one (fixtures; numbers computed by hand).
add_test(NAME lab_report COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/report_lab_test.py ${CMAKE_SOURCE_DIR})
set_tests_properties(lab_report PROPERTIES TIMEOUT ${timeout_300})
