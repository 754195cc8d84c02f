# Design experiment: the programmer's restore-before-save warning on vs off, between
# groups. Participant p is in conditions[(p - 1) % 2], so the groups alternate and get the same
# population (one profile, varied per participant): 100 participants per group.
# summary.json "conditions" and "comparisons" (difference in mean PAC-U-style level on - off with
# a 95 % bootstrap interval, permutation and Mann-Whitney p-values, and the power of a real study
# with n = 7, 15, 30, 60 per group); the report shows them (docs/study.md "Design experiments").
# Run (about 1.5 hours on 2 idle cores; or shard it, docs/running-on-a-cluster.md):
#   ersa study scenarios/studies/warning_ab.yaml --out out/warning_ab --jobs 2
version: 1
name: warning_ab
scenario: ../dip_or_place.yaml
participants: 200
base_seed: 14
population:
  # The population fitted to the paper's study (scenarios/studies/paper_population.yaml): one
  # profile whose error rates and noticing are drawn per participant from its seed, so the
  # alternating conditions get the same population (a quota over two profiles would alternate in
  # step with the conditions and confound them; a profile may be listed once).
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
