# The YAML archive and the documenter of the field declarations (sim/ersa/fields.hpp).
add_library(ersa_config STATIC fields_yaml.cpp)
target_include_directories(ersa_config PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/sim> $<INSTALL_INTERFACE:include>)
target_link_libraries(ersa_config PUBLIC ersa_core yaml-cpp)
