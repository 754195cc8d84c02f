# The glue between the Bullet world, the renderer and perception: the cell's render scene, its
# cameras and the engine's PerceptionPort. docs/cameras.md.
file(GLOB ERSA_CELL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ersa_cell STATIC ${ERSA_CELL_SOURCES})
target_include_directories(ersa_cell PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/sim> $<INSTALL_INTERFACE:include>)
target_link_libraries(ersa_cell
  PUBLIC ersa_world ersa_render ersa_perception ersa_robot ersa_core Eigen3::Eigen opencv_core)
