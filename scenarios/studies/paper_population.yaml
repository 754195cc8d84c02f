# The population fitted by `ersa calibrate ../calibration/paper.yaml` (calibration 'paper',
# 2 rounds x 4 points x 30 participants, seed 7001). Fitted:
#   recovery.ask_probability = 0.1312 (spread +-0.03)
#   errors.forgot_save = 0.5375 (spread +-0.1)
# base_seed differs from the calibration's: running this study is a held-out check. Fit report: docs/study.md.
version: 1
name: paper_population
scenario: ../dip_or_place.yaml
participants: 200
base_seed: 7002
population:
  assignment: quota
  profile_dir: ""
  profiles:
    - name: typical
      weight: 1.0
      vary:
        errors.botched_gesture:
          uniform: [0.01, 0.05]
        errors.forgot_branch:
          uniform: [0.0, 0.05]
        errors.forgot_save:
          uniform: [0.4375, 0.6375]
          min: 0.05
          max: 0.8
        errors.wrong_link:
          uniform: [0.02, 0.1]
        recovery.ask_probability:
          uniform: [0.1012, 0.1612]
          min: 0.0
          max: 0.25
        recovery.hint_after_failures:
          choice: [2.0, 3.0]
        recovery.notice_failed_run:
          uniform: [0.6, 1.0]
        recovery.notice_restore_warning:
          uniform: [0.5, 1.0]
        recovery.notice_wrong_state:
          uniform: [0.4, 0.9]
conditions: []
test:
  schedule: ""
  seed: shared
limits:
  teach_s: 1800.0
  run_s: 900.0
rubric: ../rubric.yaml
