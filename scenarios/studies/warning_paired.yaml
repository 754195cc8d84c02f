# Design experiment, paired (docs/study.md "Design experiments"): the programmer's
# restore-before-save warning on vs off for the same simulated people. Participants 2k-1 and 2k
# are one person (same seed, profile draws and test), taught once with the warning and once
# without, so the difference per person is the warning's effect alone: 100 persons, 200 sessions.
# summary.json "comparisons"[0]["paired"]: mean difference with a bootstrap interval over persons,
# sign-flip and Wilcoxon p-values, the power of a real within-subject study of 7-60 people.
# Run (about 75 min on 2 idle cores; or shard it, docs/running-on-a-cluster.md):
#   ersa study scenarios/studies/warning_paired.yaml --out out/warning_paired --jobs 2
version: 1
name: warning_paired
scenario: ../dip_or_place.yaml
participants: 200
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
limits: {teach_s: 1800, run_s: 900}
rubric: ../rubric.yaml
