# An expert participant (format: docs/formats/profile.md): quick, precise, crisp gestures, no
# errors; notices every contradicting feedback.
version: 1
name: expert
speed: {reach_peak_speed: [0.35, 0.55], pause: [1.0, 1.3], think: [0.2, 0.6], hesitation_probability: 0.0}
precision: {position_sd_m: 0.001}
gestures: {pin_depth_m: 0.030, pin_time_s: 0.30, twist_angle_rad: 0.60, twist_time_s: 0.35,
           circle_radius_m: 0.05, circle_time_s: 1.8, circle_turns: 1.02,
           amplitude_spread: 0.10, timing_spread: 0.10, sloppiness: 0.7}
errors: {forgot_save: 0.0, wrong_link: 0.0, forgot_branch: 0.0, botched_gesture: 0.0}
recovery: {notice_probability: 1.0, notice_refused_link: 1.0, notice_wrong_state: 1.0,
           notice_restore_warning: 1.0, notice_failed_run: 1.0, max_repairs: 2, test_run_after_teaching: true, hint_after_failures: 3, max_attempts: 8}
