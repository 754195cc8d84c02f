# The task above the world: what the task is and what happens to the objects between the physics
# steps (the arrival schedule, the attendant). Includes sim/world, never the other way round.
file(GLOB ERSA_TASK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ersa_task STATIC ${ERSA_TASK_SOURCES})
target_include_directories(ersa_task PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/sim> $<INSTALL_INTERFACE:include>)
target_link_libraries(ersa_task PUBLIC ersa_world ersa_config ersa_core yaml-cpp Eigen3::Eigen)
