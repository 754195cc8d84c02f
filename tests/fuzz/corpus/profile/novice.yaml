# A novice: slow, hesitant, sloppy gestures, frequent errors (forgetting to save before restore is
# the study's most frequent), notices fewer of them, asks for hints after two failed attempts.
version: 1
name: novice
speed: {reach_peak_speed: [0.18, 0.35], pause: [1.1, 1.6], think: [0.8, 2.5], hesitation_probability: 0.3}
precision: {position_sd_m: 0.0025}
gestures: {pin_depth_m: 0.025, pin_time_s: 0.40, twist_angle_rad: 0.50, twist_time_s: 0.45,
           circle_radius_m: 0.05, circle_time_s: 2.3, circle_turns: 1.02,
           amplitude_spread: 0.25, timing_spread: 0.25, sloppiness: 1.5}
errors: {forgot_save: 0.5, wrong_link: 0.2, forgot_branch: 0.2, botched_gesture: 0.12}
recovery: {notice_probability: 0.8, notice_refused_link: 0.8, notice_wrong_state: 0.8,
           notice_restore_warning: 0.8, notice_failed_run: 0.8, max_repairs: 2, test_run_after_teaching: true, hint_after_failures: 2, max_attempts: 6}
