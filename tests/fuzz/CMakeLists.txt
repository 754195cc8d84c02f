# libFuzzer targets of the readers of outside input (docs/reliability.md). Built by the `fuzz`
# preset only (clang, ERSA_FUZZ=ON): that build holds the reader libraries and these targets, not
# the world, renderer or command line. ctest -L fuzz runs each for a fixed number of inputs.
set(ERSA_FUZZ_RUNS 20000 CACHE STRING "inputs per fuzz target in ctest -L fuzz")

# The YAML readers, compiled here from their sources (their own libraries pull in Bullet and GL).
add_library(ersa_fuzz_yaml STATIC
  ${CMAKE_SOURCE_DIR}/sim/world/scenario.cpp
  ${CMAKE_SOURCE_DIR}/sim/world/fixture.cpp
  ${CMAKE_SOURCE_DIR}/sim/task/scenario.cpp
  ${CMAKE_SOURCE_DIR}/sim/task/scenario_yaml.cpp
  ${CMAKE_SOURCE_DIR}/sim/task/roles.cpp
  ${CMAKE_SOURCE_DIR}/sim/operator/plan.cpp
  ${CMAKE_SOURCE_DIR}/sim/operator/profile.cpp
  ${CMAKE_SOURCE_DIR}/study/schedule.cpp
  ${CMAKE_SOURCE_DIR}/study/pacu.cpp
  ${CMAKE_SOURCE_DIR}/study/configuration.cpp
  ${CMAKE_SOURCE_DIR}/study/batch/study_spec.cpp
  ${CMAKE_SOURCE_DIR}/study/batch/seeds.cpp
  ${CMAKE_SOURCE_DIR}/sim/train/protocol.cpp
  ${CMAKE_SOURCE_DIR}/sim/cell/motion_record.cpp)
target_include_directories(ersa_fuzz_yaml PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/sim ${CMAKE_SOURCE_DIR}/study)
target_include_directories(ersa_fuzz_yaml SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS} ${BULLET_INCLUDE_DIRS})
target_link_libraries(ersa_fuzz_yaml PUBLIC ersa_core ersa_config ersa_data yaml-cpp Eigen3::Eigen nlohmann_json::nlohmann_json)

set(_targets program session scenario plan profile schedule rubric study train_message motion program_history)
set(_i 0)
set(_fuzz_exes)
foreach(name ${_targets})
  math(EXPR _i "${_i} + 1")
  add_executable(fuzz_${name} fuzz_readers.cpp)
  list(APPEND _fuzz_exes fuzz_${name})
  target_compile_definitions(fuzz_${name} PRIVATE ERSA_FUZZ_TARGET=${_i})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  if(_i GREATER 2 AND NOT name STREQUAL "program_history")
    target_compile_definitions(fuzz_${name} PRIVATE ERSA_FUZZ_YAML=1)
    target_link_libraries(fuzz_${name} PRIVATE ersa_fuzz_yaml)
  else()
    target_link_libraries(fuzz_${name} PRIVATE ersa_core)
  endif()
  # A fresh output corpus per run (the checked-in one stays as it is); > 1 s per input is a hang.
  add_test(NAME fuzz.${name}
           COMMAND ${CMAKE_COMMAND} -E env ERSA_DATA_DIR=${CMAKE_BINARY_DIR}/share/ersa
                   ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh $<TARGET_FILE:fuzz_${name}> ${ERSA_FUZZ_RUNS}
                   ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name} ${CMAKE_CURRENT_BINARY_DIR}/work_${name})
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 900)
endforeach()

# The long run: 10^6 inputs or an hour per target (not part of ctest).
add_custom_target(fuzz_bench COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_bench.sh ${CMAKE_BINARY_DIR} 1000000 3600
                  DEPENDS ${_fuzz_exes} USES_TERMINAL)
