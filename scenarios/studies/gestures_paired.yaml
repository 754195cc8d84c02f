# Design experiment, paired (docs/study.md "Gestures in place of buttons"): the paper's last
# future-work idea, the keypad's OBJECT, GRIPPER, BRANCH and VARIABLE replaced by haptic gestures
# (point, lift twice, tap twice, wiggle; docs/gestures.md), UNDO, RUN and LOOP kept as buttons.
# Participants 2k-1 and 2k are one person (same seed, profile draws and test), taught once with
# the paper's buttons and once with the gestures: 30 persons, 60 sessions. A botched gesture is a
# near miss, or (interface gestures, gestures.confusion_share) made like the paper gesture it
# resembles and taken for that command (errors.confused_gesture). The population is the one
# fitted to the paper's study (paper_population.yaml), as in warning_paired.yaml.
# Run (about 10 min on 2 cores; table and reading: docs/study.md):
#   ersa study scenarios/studies/gestures_paired.yaml --out out/gestures_paired --jobs 2
version: 1
name: gestures_paired
scenario: ../dip_or_place.yaml
participants: 60
base_seed: 16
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
  - name: buttons
    set: {}
  - name: gestures
    set:
      system.interface.object: point
      system.interface.gripper: lift_twice
      system.interface.branch: tap_twice
      system.interface.variable: wiggle
test:
  seed: shared
limits: {teach_s: 1800, run_s: 900}
rubric: ../rubric.yaml
