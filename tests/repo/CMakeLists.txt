# The repository reads as a reference: no journal folder, no machine paths, no session or issue
# numbers, no folder outside the tree named as a source (check_hygiene.py says each rule).
add_test(NAME repo.hygiene COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_hygiene.py ${CMAKE_SOURCE_DIR})
add_test(NAME repo.hygiene_finds_planted_faults COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_hygiene_planted.py)
set_tests_properties(repo.hygiene repo.hygiene_finds_planted_faults PROPERTIES LABELS repo TIMEOUT 60)
# The layers of docs/design.md: every folder includes only what its row allows (sim/world nothing of the task).
add_test(NAME repo.layers COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py ${CMAKE_SOURCE_DIR})
add_test(NAME repo.layers_finds_planted_faults COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_layers_planted.py ${CMAKE_SOURCE_DIR})
# The fuzz preset configures (the default suite's check of what ./test.sh's fuzz part builds).
add_test(NAME repo.fuzz_preset_configures
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_configures.sh ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/fuzz_configures)
set_tests_properties(repo.fuzz_preset_configures PROPERTIES LABELS repo TIMEOUT 300 SKIP_RETURN_CODE 77)
