cmake_minimum_required(VERSION 3.25)
project(ersa_sim VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(ERSA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ERSA_BUILD_TESTS "Build the GoogleTest suites" ON)
option(ERSA_BUILD_BENCH "Build the benchmark programs" ON)
option(ERSA_FUZZ "Build only the readers of outside input and their libFuzzer targets (clang; the fuzz preset)" OFF)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(ERSA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # Eigen stops trusting glibc's 16-byte malloc alignment under ASan (__SANITIZE_ADDRESS__) and
  # switches to its own offset allocations; memory then crosses into the distribution's
  # liborocos-kdl (built without ASan, plain malloc/free) and ASan reports a bad free in KDL's
  # destructors. Keep Eigen's allocation ABI as in the libraries we link.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

if(ERSA_FUZZ)
  # libFuzzer's coverage in every reader library, ASan + UBSan everywhere (docs/reliability.md).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  set(ERSA_BUILD_TESTS OFF)
  set(ERSA_BUILD_BENCH OFF)
endif()

include(cmake/Dependencies.cmake)
# Before any add_subdirectory: install destinations (python/, cmake/Install.cmake) use its
# variables, which are empty on a first configure if it is included later.
include(GNUInstallDirs)

# The programs find their data at run time (sim/data/data_dir.hpp): the build tree gets a
# share/ersa whose entries link to the sources, laid out as an install's share/ersa.
set(ERSA_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/share/ersa)
foreach(entry assets scenarios study/report docs web)
  get_filename_component(_name ${entry} NAME)
  if(NOT EXISTS ${CMAKE_BINARY_DIR}/share/ersa/${_name})
    file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/${entry} ${CMAKE_BINARY_DIR}/share/ersa/${_name} SYMBOLIC)
  endif()
endforeach()
# Tests and benchmarks (only they) read test data from the source tree through this header.
configure_file(cmake/ersa_source_dir.hpp.in ${CMAKE_BINARY_DIR}/generated/ersa_source_dir.hpp @ONLY)

# Dependencies point one way: headless -> study -> operator -> (task, render, perception)
# -> world -> robot -> ersa. Each directory has its own CMakeLists.txt; a directory without one is skipped.
set(ERSA_DIRS sim/ersa sim/data sim/config sim/robot sim/world sim/task sim/render sim/perception sim/cell sim/operator sim/train sim/lab study study/batch headless)
if(ERSA_FUZZ)
  set(ERSA_DIRS sim/ersa sim/data sim/config)  # the readers; tests/fuzz compiles the YAML ones itself
endif()
foreach(dir ${ERSA_DIRS})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

if(NOT ERSA_FUZZ AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/python/CMakeLists.txt)
  add_subdirectory(python)
endif()

include_directories(${CMAKE_BINARY_DIR}/generated)  # tests and benchmarks only

# Time limits of the tests (ctest TIMEOUTs and the CPU budgets of tests/support/cpu_budget.py)
# are measured on the default build; the sanitizer build runs the same tests several times
# slower (docs/reliability.md), so every limit is given through ersa_test_seconds and scaled.
set(_ersa_default_scale 1)
if(ERSA_SANITIZE)
  set(_ersa_default_scale 4)
endif()
set(ERSA_TEST_TIME_SCALE ${_ersa_default_scale} CACHE STRING
    "Factor on every test time limit (1; 4 under ERSA_SANITIZE)")
# The Python interpreter is not built with the sanitizers: for the instrumented extension their
# runtime has to be loaded first, and libstdc++ right after it, or the runtime's interception of
# C++ throws finds no __cxa_throw to forward to (tests/python, tests/install).
# The interpreter's own allocations at exit are not ours to report: ASAN_OPTIONS for it.
set(ERSA_PYTHON_SANITIZER_PRELOAD "")
set(ERSA_PYTHON_ASAN_OPTIONS "detect_leaks=0:abort_on_error=1")
if(ERSA_SANITIZE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                  OUTPUT_VARIABLE _asan_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so
                  OUTPUT_VARIABLE _cxx_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(ERSA_PYTHON_SANITIZER_PRELOAD "${_asan_runtime}:${_cxx_runtime}")
endif()
function(ersa_test_seconds out_var seconds)
  math(EXPR scaled "${seconds} * ${ERSA_TEST_TIME_SCALE}")
  set(${out_var} ${scaled} PARENT_SCOPE)
endfunction()

if(ERSA_BUILD_TESTS)
  enable_testing()
  include(GoogleTest)
  foreach(dir ersa robot world task render perception cell operator train lab study batch headless config install python repo)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/${dir}/CMakeLists.txt)
      add_subdirectory(tests/${dir})
    endif()
  endforeach()
endif()

if(ERSA_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()

if(ERSA_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

if(NOT ERSA_FUZZ)  # the fuzz build has only the readers: nothing to install
  include(cmake/Install.cmake)
endif()
