# Design experiment: closing the crosses loop by linking (the study's way: a circle over
# the state where the loop begins) vs demonstrating its body a second time and pressing LOOP (the
# paper's future work: the programmer rolls the two iterations). Between groups; participant p is
# in conditions[(p - 1) % 2], and both groups are the population fitted to the paper's study
# (scenarios/studies/paper_population.yaml: one profile, varied per participant), 100 per group.
# Predicted: fewer wrong links (none can be drawn on the crosses loop when demonstrating), and the
# effect on the PAC-U-style level (summary.json "comparisons", docs/study.md).
# Run (about 1.5 hours on 2 idle cores; or shard it, docs/running-on-a-cluster.md):
#   ersa study scenarios/studies/loops_ab.yaml --out out/loops_ab --jobs 2
version: 1
name: loops_ab
scenario: ../dip_or_place.yaml
participants: 200
base_seed: 16
population:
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
  - name: link
    profile: {loops: link}
  - name: demonstrate_twice
    profile: {loops: demonstrate_twice}
test:
  seed: shared
limits: {teach_s: 1800, run_s: 900}
rubric: ../rubric.yaml
