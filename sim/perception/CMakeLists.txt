# Detection of known objects in RGB-D frames (OpenCV). Uses ersa_render only for its camera
# model; no Bullet, no world.
file(GLOB ERSA_PERCEPTION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ersa_perception STATIC ${ERSA_PERCEPTION_SOURCES})
target_include_directories(ersa_perception PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/sim> $<INSTALL_INTERFACE:include>)
target_link_libraries(ersa_perception PUBLIC ersa_core ersa_render opencv_core PRIVATE opencv_imgproc)
