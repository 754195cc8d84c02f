# Batch studies: unit tests with a stand-in participant (seconds) and acceptance tests with the
# real `ersa teach` / `ersa run` (a few minutes).
ersa_test_seconds(timeout_120 120)
ersa_test_seconds(timeout_300 300)
ersa_test_seconds(timeout_3600 3600)
ersa_test_seconds(timeout_7200 7200)
add_executable(batch_test batch_test.cpp calibration_test.cpp batch_support.cpp)
target_link_libraries(batch_test PRIVATE ersa_batch GTest::gtest_main)
gtest_discover_tests(batch_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS batch TIMEOUT ${timeout_120})
# Tests limited by the CPU time of their whole process tree (tests/support/cpu_budget.py), not by
# wall time: on a busy machine they need far more wall time than CPU. The budget is a cache
# variable (a slower machine raises it; a changed default needs a fresh configure); the wall
# TIMEOUT is only a far guard against a hang that sleeps. SCRIPT gets ersa, the source and WORK.
function(ersa_cpu_budget_test name budget_var budget_s doc script work labels timeout)
  set(${budget_var} ${budget_s} CACHE STRING "${doc}")
  ersa_test_seconds(cpu_s ${${budget_var}})
  add_test(NAME ${name}
           COMMAND ${CMAKE_SOURCE_DIR}/tests/support/cpu_budget.py ${cpu_s} --
                   ${CMAKE_CURRENT_SOURCE_DIR}/${script} $<TARGET_FILE:ersa> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/${work})
  set_tests_properties(${name} PROPERTIES LABELS "${labels}" TIMEOUT ${timeout})
endfunction()
# A whole study with the real participant (measured: docs/reliability.md).
ersa_cpu_budget_test(batch.study_acceptance ERSA_STUDY_ACCEPTANCE_CPU_S 2400 "CPU-time budget (s) of batch.study_acceptance"
                     study_acceptance.sh acceptance batch ${timeout_7200})
# ersa calibrate end to end on a tiny budget with the real participant (6 sessions).
ersa_cpu_budget_test(batch.calibrate_tiny ERSA_CALIBRATE_TINY_CPU_S 1500 "CPU-time budget (s) of batch.calibrate_tiny"
                     calibrate_tiny.sh calibrate_tiny batch ${timeout_3600})
# The drift guard of the shipped population: 60 new people of paper_population.yaml with the real
# cell; fails when their mean level leaves 2.43 +- 0.35 or forgot_save stops being the most
# frequent programming error (docs/study.md "When the population drifts"; measured 509 s of CPU).
ersa_cpu_budget_test(batch.population_guard ERSA_POPULATION_GUARD_CPU_S 2400 "CPU-time budget (s) of batch.population_guard"
                     population_guard.sh population_guard "batch;population" ${timeout_7200})
# The guard can fail: hand-made folders give exit 0, 1 (drifted mean, another top error) and 2.
add_test(NAME batch.population_guard_fails
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/heldout_guard_fixtures.py ${CMAKE_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/population_guard_fixtures)
set_tests_properties(batch.population_guard_fails PROPERTIES LABELS batch TIMEOUT ${timeout_120})
# The design experiments' copies of the fitted population equal scenarios/studies/paper_population.yaml.
add_test(NAME batch.population_copies
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_population_copies.py ${CMAKE_SOURCE_DIR})
set_tests_properties(batch.population_copies PROPERTIES LABELS batch TIMEOUT ${timeout_120})
# A full disk while a study runs (stand-in participants, a 1 MiB tmpfs; skipped where no tmpfs
# can be mounted). Seconds.
add_test(NAME batch.full_disk
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/full_disk_test.sh $<TARGET_FILE:ersa> ${CMAKE_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/full_disk)
set_tests_properties(batch.full_disk PROPERTIES LABELS batch TIMEOUT ${timeout_300} SKIP_RETURN_CODE 77)
# How `ersa study` stops on SIGTERM / SIGINT / SIGHUP: the signal at each point of a participant's
# stages, with and without a grace time (stand-in participants; under a minute, mostly sleeps).
add_test(NAME batch.stop_signals
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/stop_signals_test.sh $<TARGET_FILE:ersa> ${CMAKE_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/stop_signals)
set_tests_properties(batch.stop_signals PROPERTIES LABELS batch TIMEOUT ${timeout_300})
# The scripts of docs/running-on-a-cluster.md are the files in scripts/cluster/, verbatim.
add_test(NAME batch.cluster_docs
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_cluster_docs.py ${CMAKE_SOURCE_DIR})
set_tests_properties(batch.cluster_docs PROPERTIES LABELS batch TIMEOUT ${timeout_120})
# The job array and merge job of docs/running-on-a-cluster.md on a private single-node Slurm with
# the real participant, two shards preempted midway (measured: docs/running-on-a-cluster.md).
# Skipped (77) where Slurm cannot be started (not root, slurm-wlm or munge missing).
# It waits at most slurm_wait_s for the jobs, then fails and tears the cluster down itself.
ersa_test_seconds(timeout_1800 1800)
ersa_test_seconds(slurm_wait_s 900)
add_test(NAME batch.slurm
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:ersa> ${CMAKE_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/slurm ${slurm_wait_s})
set_tests_properties(batch.slurm PROPERTIES LABELS "batch;slurm" TIMEOUT ${timeout_1800} SKIP_RETURN_CODE 77)
