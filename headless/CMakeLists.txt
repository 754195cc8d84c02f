# The `ersa` command: one binary, one file per subcommand. Subcommands whose parts have not
# landed yet are compiled in only when their libraries exist.
set(ERSA_CLI_SOURCES main.cpp cli_common.cpp cmd_validate.cpp cmd_dot.cpp cmd_recognize.cpp)
add_executable(ersa ${ERSA_CLI_SOURCES})
target_link_libraries(ersa PRIVATE ersa_core ersa_robot CLI11::CLI11)
target_include_directories(ersa PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(ersa PRIVATE ERSA_VERSION="${PROJECT_VERSION}")
