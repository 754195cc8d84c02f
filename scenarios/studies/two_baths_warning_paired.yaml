# Design experiment, paired (docs/study.md "Design experiments"): the programmer's
# restore-before-save warning on vs off on the two-baths task (scenarios/two_baths.yaml), where
# it can tell a participant something new: a green branch taught without its save still moves
# while teaching (the variable holds the last red pickup), so without the warning nothing shows
# the slip until a test run (the task's arrivals start with two reds for this). Participants 2k-1 and 2k are one person (same seed, profile draws
# and test) with and without the warning: 30 persons, 60 sessions. The population is the one
# fitted to the paper's study (as warning_paired.yaml).
# Run (about 7 min on 2 cores; table and reading: docs/study.md):
#   ersa study scenarios/studies/two_baths_warning_paired.yaml --out out/two_baths_warning --jobs 2
version: 1
name: two_baths_warning_paired
scenario: ../two_baths.yaml
participants: 60
base_seed: 14
design: paired
population:
  # The population fitted to the paper's study (paper_population.yaml), as in warning_ab.yaml.
  assignment: quota
  profiles:
    - name: typical
      weight: 1
      vary:
        errors.botched_gesture: {uniform: [0.01, 0.05]}
        errors.forgot_branch: {uniform: [0.0, 0.05]}
        errors.forgot_save: {uniform: [0.4375, 0.6375], min: 0.05, max: 0.8}
        errors.wrong_link: {uniform: [0.02, 0.1]}
        recovery.ask_probability: {uniform: [0.1012, 0.1612], min: 0.0, max: 0.25}
        recovery.hint_after_failures: {choice: [2, 3]}
        recovery.notice_failed_run: {uniform: [0.6, 1.0]}
        recovery.notice_restore_warning: {uniform: [0.5, 1.0]}
        recovery.notice_wrong_state: {uniform: [0.4, 0.9]}
conditions:
  - name: warning_on
    set: {system.programmer.warn_restore_before_save: "true"}
  - name: warning_off
    set: {system.programmer.warn_restore_before_save: "false"}
test:
  seed: shared
  schedule: ../schedules/two_baths_mixed8.yaml
limits: {teach_s: 1800, run_s: 900}
rubric: ../rubric.yaml
