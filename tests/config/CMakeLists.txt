ersa_test_seconds(timeout_300 300)
add_executable(test_configuration test_configuration.cpp)
target_link_libraries(test_configuration PRIVATE ersa_study ersa_batch ersa_operator ersa_config GTest::gtest_main)
gtest_discover_tests(test_configuration DISCOVERY_TIMEOUT 60 PROPERTIES LABELS config)

# A session log of one gesture, made through the robot's IK (for the CLI test).
add_executable(make_gesture_session make_gesture_session.cpp ${CMAKE_SOURCE_DIR}/tests/ersa/gesture_generator.cpp)
target_link_libraries(make_gesture_session PRIVATE ersa_robot ersa_core)
target_include_directories(make_gesture_session PRIVATE ${CMAKE_SOURCE_DIR}/tests/ersa)

add_test(NAME config.cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/config_cli_test.sh $<TARGET_FILE:ersa>
         $<TARGET_FILE:make_gesture_session> ${CMAKE_SOURCE_DIR})
add_test(NAME config.no_threshold_literals COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_threshold_literals.py ${CMAKE_SOURCE_DIR})
set_tests_properties(config.cli config.no_threshold_literals PROPERTIES LABELS config TIMEOUT ${timeout_300})
