# The ERSA engine. Robot-agnostic: Eigen and nlohmann-json only, nothing else from sim/.
file(GLOB ERSA_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ersa_core STATIC ${ERSA_CORE_SOURCES})
target_include_directories(ersa_core PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/sim> $<INSTALL_INTERFACE:include>)
target_link_libraries(ersa_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
