# The `ersa` command: one binary, one file per subcommand (cmd_*.cpp registers itself with
# ERSA_REGISTER_COMMAND).
file(GLOB ERSA_CLI_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(ersa main.cpp cli_common.cpp version.cpp ${ERSA_CLI_COMMANDS})
target_link_libraries(ersa PRIVATE ersa_core ersa_robot ersa_world ersa_render ersa_perception ersa_cell ersa_operator
                                   ersa_train ersa_train_server ersa_lab ersa_study ersa_batch ersa_config CLI11::CLI11)
target_include_directories(ersa PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(ersa PRIVATE ERSA_VERSION="${PROJECT_VERSION}")
# The commit into --version and version.txt, checked at every build, rewritten only on a change.
add_custom_target(ersa_commit
                  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${CMAKE_BINARY_DIR}/generated/ersa_commit.hpp
                          -P ${CMAKE_SOURCE_DIR}/cmake/write_commit.cmake
                  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/ersa_commit.hpp VERBATIM)
add_dependencies(ersa ersa_commit)
target_include_directories(ersa PRIVATE ${CMAKE_BINARY_DIR}/generated)
