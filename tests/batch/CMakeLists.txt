# Batch studies: unit tests with a stand-in participant (seconds) and acceptance tests with the
# real `ersa teach` / `ersa run` (a few minutes).
add_executable(batch_test batch_test.cpp)
target_link_libraries(batch_test PRIVATE ersa_batch GTest::gtest_main)
gtest_discover_tests(batch_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS batch TIMEOUT 120)
add_test(NAME batch.study_acceptance
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/study_acceptance.sh $<TARGET_FILE:ersa> ${CMAKE_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/acceptance)
set_tests_properties(batch.study_acceptance PROPERTIES LABELS batch TIMEOUT 900)
