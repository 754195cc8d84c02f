# typical with the parameters paper_population (base_seed 7002) drew for participant 2: the
# regrasp of a wrongly grasped cube leaves a dip cylinder on the rectangle's border (test_teach_repair.cpp)
version: 1
name: typical
speed: {reach_peak_speed: [0.25, 0.45], pause: [1.0, 1.4], think: [0.4, 1.5], hesitation_probability: 0.1}
precision: {position_sd_m: 0.0015}
gestures: {pin_depth_m: 0.028, pin_time_s: 0.35, twist_angle_rad: 0.55, twist_time_s: 0.40, circle_radius_m: 0.05, circle_time_s: 2.0, circle_turns: 1.02, amplitude_spread: 0.15, timing_spread: 0.15, sloppiness: 1.0}
errors: {forgot_save: 0.29833081826284846, wrong_link: 0.057052238903971764, forgot_branch: 0.0087870635522366135, botched_gesture: 0.017341408206791926}
recovery: {notice_probability: 0.9, notice_refused_link: 0.9, notice_wrong_state: 0.55753911892051666, notice_restore_warning: 0.76879397738321653, notice_failed_run: 0.82276767847253751, max_repairs: 2, test_run_after_teaching: true, hint_after_failures: 3, max_attempts: 8, ask_probability: 0.1278095875154962}
