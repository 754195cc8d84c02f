# The engine as an installed package: cmake --install, then an out-of-tree project
# (examples/real_robot) built against it with find_package(ersa), and the installed command
# run away from the source tree.
ersa_test_seconds(timeout_900 900)
add_test(NAME install.package
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(install.package PROPERTIES LABELS install TIMEOUT ${timeout_900}
                     ENVIRONMENT "ERSA_TEST_PYTHON_PRELOAD=${ERSA_PYTHON_SANITIZER_PRELOAD};ERSA_TEST_PYTHON_ASAN_OPTIONS=${ERSA_PYTHON_ASAN_OPTIONS}")
