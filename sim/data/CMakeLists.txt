# Run-time lookup of the shipped data directory (no source path compiled in).
add_library(ersa_data STATIC data_dir.cpp)
target_include_directories(ersa_data PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/sim> $<INSTALL_INTERFACE:include>)
