# The base study of scenarios/calibration/paper.yaml: who a "non-expert after the tutorial" is
# before the fit. The population is the typical profile with the spread between people drawn per
# participant; `ersa calibrate` adds the free parameters (recovery.ask_probability,
# errors.forgot_save) as further `vary` entries at each design point. Not meant to be run alone
# (participants and base_seed are set by the calibration).
version: 1
name: paper_base
scenario: ../dip_or_place.yaml
participants: 1
base_seed: 1
population:
  assignment: quota
  profiles:
    - name: typical
      weight: 1
      vary:
        # Fixed assumptions (not fitted): the paper names only the ranking of these.
        errors.wrong_link: {uniform: [0.02, 0.10]}
        errors.forgot_branch: {uniform: [0.0, 0.05]}
        errors.botched_gesture: {uniform: [0.01, 0.05]}
        recovery.notice_restore_warning: {uniform: [0.5, 1.0]}
        recovery.notice_failed_run: {uniform: [0.6, 1.0]}
        recovery.notice_wrong_state: {uniform: [0.4, 0.9]}
        recovery.hint_after_failures: {choice: [2, 3]}
test:
  seed: shared
limits: {teach_s: 1800, run_s: 900}
rubric: ../rubric.yaml
