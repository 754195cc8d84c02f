# `import ersa` (docs/python.md): the C++ part _ersa (pybind11, Debian's pybind11-dev) plus the
# pure-Python package python/ersa. The build tree's python/ is importable (PYTHONPATH), the
# install puts the package under lib/python3/dist-packages.
# Debian's interpreter (the tests run /usr/bin/python3), not whatever python3 is first on PATH.
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(WARNING "python3-dev or pybind11-dev missing: the Python binding is not built (scripts/install-deps.sh installs them)")
  return()
endif()
set_target_properties(ersa_core ersa_robot ersa_data PROPERTIES POSITION_INDEPENDENT_CODE ON)
pybind11_add_module(_ersa _ersa.cpp)
target_link_libraries(_ersa PRIVATE ersa_core ersa_robot ersa_data)
set_target_properties(_ersa PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/ersa)
configure_file(ersa/__init__.py ${CMAKE_BINARY_DIR}/python/ersa/__init__.py COPYONLY)
install(TARGETS _ersa LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages/ersa)
install(FILES ersa/__init__.py DESTINATION ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages/ersa)
