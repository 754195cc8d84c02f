# import ersa (python/): Python's unittest over the binding, with the build tree's package.
ersa_test_seconds(timeout_300 300)
if(TARGET _ersa)
  set(python_env "PYTHONPATH=${CMAKE_BINARY_DIR}/python" "ERSA_SOURCE_DIR=${CMAKE_SOURCE_DIR}"
      "MAKE_SESSION=$<TARGET_FILE:make_gesture_session>")
  if(ERSA_SANITIZE)  # the uninstrumented interpreter: see ERSA_PYTHON_SANITIZER_PRELOAD
    list(APPEND python_env "LD_PRELOAD=${ERSA_PYTHON_SANITIZER_PRELOAD}" "ASAN_OPTIONS=${ERSA_PYTHON_ASAN_OPTIONS}")
  endif()
  add_test(NAME python.binding COMMAND /usr/bin/python3 -m unittest -v test_ersa WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(python.binding PROPERTIES LABELS python TIMEOUT ${timeout_300} ENVIRONMENT "${python_env}")
endif()
