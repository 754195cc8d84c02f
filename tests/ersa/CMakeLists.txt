file(GLOB ERSA_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*_support.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/gesture_generator.cpp)
add_executable(ersa_tests ${ERSA_TEST_SOURCES})
target_link_libraries(ersa_tests PRIVATE ersa_core GTest::gtest_main)
target_include_directories(ersa_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
gtest_discover_tests(ersa_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ersa)
