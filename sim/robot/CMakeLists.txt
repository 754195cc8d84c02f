# Robot model (URDF via urdfdom), kinematics, dynamics and inverse kinematics (orocos-kdl).
file(GLOB ERSA_ROBOT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ersa_robot STATIC ${ERSA_ROBOT_SOURCES})
target_include_directories(ersa_robot PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/sim> $<INSTALL_INTERFACE:include>)
target_link_libraries(ersa_robot PUBLIC Eigen3::Eigen ersa::kdl ersa_data PRIVATE PkgConfig::URDFDOM)
