# Robot model, kinematics, dynamics, IK; plus checks of the generated assets.
add_executable(robot_tests
  test_robot_model.cpp test_kinematics.cpp test_dynamics.cpp test_inverse_kinematics.cpp)
target_link_libraries(robot_tests PRIVATE ersa_robot GTest::gtest_main)
target_compile_definitions(robot_tests PRIVATE ERSA_ROBOT_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(robot_tests TEST_PREFIX "robot." DISCOVERY_TIMEOUT 60)

find_program(CHECK_URDF_PROGRAM check_urdf)
if(CHECK_URDF_PROGRAM)
  add_test(NAME robot.check_urdf COMMAND ${CHECK_URDF_PROGRAM} ${CMAKE_SOURCE_DIR}/assets/robot/lwr4_2f85.urdf)
  set_tests_properties(robot.check_urdf PROPERTIES PASS_REGULAR_EXPRESSION "Successfully Parsed XML")
endif()
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME robot.assets_regenerate
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_assets_regenerate.py ${CMAKE_SOURCE_DIR}/assets)
endif()
