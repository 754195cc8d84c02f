# The YAML archive and the documenter of the field declarations (sim/ersa/fields.hpp).
add_library(ersa_config STATIC fields_yaml.cpp)
target_include_directories(ersa_config PUBLIC ${CMAKE_SOURCE_DIR}/sim)
target_link_libraries(ersa_config PUBLIC ersa_core yaml-cpp)
