# A typical participant: moderate speed and precision, occasional errors, notices most of them.
version: 1
name: typical
speed: {reach_peak_speed: [0.25, 0.45], pause: [1.0, 1.4], think: [0.4, 1.5], hesitation_probability: 0.1}
precision: {position_sd_m: 0.0015}
gestures: {pin_depth_m: 0.028, pin_time_s: 0.35, twist_angle_rad: 0.55, twist_time_s: 0.40,
           circle_radius_m: 0.05, circle_time_s: 2.0, circle_turns: 1.02,
           amplitude_spread: 0.15, timing_spread: 0.15, sloppiness: 1.0}
errors: {forgot_save: 0.15, wrong_link: 0.05, forgot_branch: 0.05, botched_gesture: 0.04}
recovery: {notice_probability: 0.9, notice_refused_link: 0.9, notice_wrong_state: 0.9,
           notice_restore_warning: 0.9, notice_failed_run: 0.9, max_repairs: 2, test_run_after_teaching: true, hint_after_failures: 3, max_attempts: 8}
