// Haptic gesture recognition from the arm's own motion (docs/gestures.md).
//
// Robot-agnostic: the caller computes the TCP pose (forward kinematics) and passes it with the
// last joint's angle; the recognizer never sees a robot model. Per sample it low-pass filters
// the TCP's translational and rotational velocity, segments the stream into standstills and
// motions with hysteresis, and classifies each motion between two standstills as pin_down,
// pin_up, twist_cw, twist_ccw, circle or plain guiding. A motion also ends at a short rest back
// at the pose it started from, found on the smoothed path (independent of how abruptly the hand
// stopped); a motion that ended away from its start may be classified together with the next
// (a slow pin's turning point). Work per sample is bounded by the smoothing window (at most
// end_rest_smoothing_s * 1 kHz samples) except the classification at the end of a segment,
// which is bounded by the segment buffer's fixed capacity (2 * max_segment_duration_s /
// buffer_period_s points, for a merged pair).
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "ersa/fields.hpp"
#include "ersa/expected.hpp"

namespace ersa {

// The first five are the paper's (moves, save, restore, link); the last four can stand in for a
// keypad button (system.interface, docs/gestures.md "Gestures in place of buttons").
enum class GestureKind { Guiding, PinDown, PinUp, TwistCw, TwistCcw, Circle, Point, LiftTwice, TapTwice, Wiggle };
inline constexpr int kGestureKindCount = 10;

// guiding, pin_down, pin_up, twist_cw, twist_ccw, circle, point, lift_twice, tap_twice, wiggle
std::string_view to_string(GestureKind k);
std::optional<GestureKind> gesture_kind_from_string(std::string_view s);
// point, lift_twice, tap_twice, wiggle: the gestures an interface may give a button's command.
bool is_interface_gesture(GestureKind k);

// The gestures a recognizer classifies. The paper's five always; an interface gesture only when
// the interface uses it, so a configuration without them classifies exactly as before (a pin
// with two dips stays a pin down when no command is made by tapping twice).
struct GestureSet {
  unsigned mask = 0;
  static GestureSet classic();  // pins, twists, circle
  static GestureSet all();      // ... and every interface gesture
  bool has(GestureKind k) const { return (mask >> static_cast<unsigned>(k)) & 1u; }
  GestureSet& add(GestureKind k) {
    mask |= 1u << static_cast<unsigned>(k);
    return *this;
  }
  bool operator==(const GestureSet&) const = default;
};

// Gesture: all criteria of `kind` passed. Rejected: close to `kind` but at least one criterion
// failed (see `reason`). Guiding: not close to any gesture (kind == Guiding).
enum class SegmentVerdict { Gesture, Rejected, Guiding };
std::string_view to_string(SegmentVerdict v);

struct MotionSample {
  double t = 0.0;                                           // s, strictly increasing
  Eigen::Isometry3d X_world_tcp = Eigen::Isometry3d::Identity();
  double q_last = 0.0;                                      // last joint angle, rad
};

// Every threshold of the recognizer; defaults and rationale in docs/gestures.md.
struct RecognizerConfig {
  // Standstill segmentation.
  double velocity_filter_tau_s = 0.07;          // each of two cascaded first-order low-passes
  double standstill_enter_speed_mps = 0.010;    // below this (and the rate below) ...
  double standstill_enter_rate_radps = 0.08;
  double standstill_min_duration_s = 0.30;      // ... for this long: standstill
  double standstill_leave_speed_mps = 0.025;    // above this (or the rate above): motion
  double standstill_leave_rate_radps = 0.25;
  double standstill_pose_window_s = 0.5;        // averaging window of the standstill pose

  // End of a gesture from the path itself (docs/gestures.md, "End of a gesture"): a rest back
  // at the pose the motion started from ends the motion after end_rest_duration_s, however
  // abruptly the hand stopped; the velocity filter's settling is not waited for.
  double end_rest_duration_s = 0.2;             // rest measured on the smoothed path
  double end_rest_smoothing_s = 0.1;            // moving average of the path (tremor)
  double end_rest_radius_m = 0.0015;            // smoothed path within this of the rest's mean ...
  double end_rest_angle_rad = 0.02;             // ... and last joint and tool axis within this
  double end_home_ratio = 0.5;                  // back home: offset from the start <= ratio * largest excursion
  // A motion that ended away from its start (the slow turning point of a pin or twist looks
  // like a rest) and a next motion starting within this pause are also classified together.
  double merge_max_pause_s = 0.6;

  // Segment buffer.
  double buffer_period_s = 0.02;                // decimation of the stored path
  double preroll_s = 0.3;                       // path kept from before the motion was detected
  double max_segment_duration_s = 8.0;          // longer motions are plain guiding

  // Pin down / pin up (down then up / up then down, back to the start).
  double pin_min_duration_s = 0.2;
  double pin_max_duration_s = 3.0;
  double pin_min_depth_m = 0.010;
  double pin_max_depth_m = 0.150;
  double pin_max_lateral_ratio = 0.5;           // horizontal excursion / depth
  double pin_max_overshoot_ratio = 0.35;        // travel the other way / depth
  double pin_max_return_ratio = 0.35;           // |end - start| / depth
  double pin_max_twist_rad = 0.26;              // last-joint excursion (15 deg)
  double pin_max_tilt_rad = 0.35;               // tool-axis tilt (20 deg)
  // A pin too small to leave the standstill (a stir) is answered as a near miss from this
  // fraction of pin_min_depth_m: the TCP follows a small, slow pin of the hand by only about 60 %
  // (the hand's low-pass and spring), so this is near_min_factor (0.3) of the hand's depth.
  double pin_stir_min_fraction = 0.2;

  // Twist of the last joint and back, TCP nearly still.
  double twist_min_duration_s = 0.2;
  double twist_max_duration_s = 3.0;
  double twist_min_angle_rad = 0.26;            // 15 deg
  double twist_max_angle_rad = 2.6;             // 150 deg
  double twist_max_return_ratio = 0.3;          // |q_end - q_start| / angle
  double twist_max_opposite_ratio = 0.3;        // excursion the other way / angle
  double twist_max_translation_m = 0.020;
  double twist_max_tilt_rad = 0.26;             // 15 deg
  // +1: a positive last-joint rotation is a right-handed rotation about the TCP z axis (the
  // approach direction). Gripper pointing down, that is clockwise seen from above: twist_cw.
  double twist_sign = 1.0;

  // Circle in a roughly horizontal plane, closed.
  double circle_min_duration_s = 0.5;
  double circle_max_duration_s = 6.0;
  double circle_min_radius_m = 0.025;
  double circle_max_radius_m = 0.150;
  double circle_min_coverage_rad = 5.24;        // 300 deg swept about the fitted centre
  double circle_max_coverage_rad = 8.73;        // 500 deg
  double circle_max_closure_ratio = 0.6;        // horizontal |end - start| / radius
  double circle_max_fit_rms_ratio = 0.25;       // RMS distance from the fitted circle / radius
  double circle_max_vertical_ratio = 0.5;       // vertical extent / radius

  // Interface gestures (classified only when an interface uses them; docs/gestures.md).
  // Point: the gripper aims at an object, then nods: its tool axis tilts and comes back, the TCP
  // nearly still. The pins allow 20 deg of tilt and the twists 15, so the least nod lies above both.
  double point_min_duration_s = 0.3;
  double point_max_duration_s = 3.0;
  double point_min_tilt_rad = 0.44;             // 25 deg
  double point_max_tilt_rad = 1.22;             // 70 deg
  double point_max_return_ratio = 0.35;         // tool-axis angle end vs start / tilt
  // TCP travel while nodding: a hand nods the gripper about where it holds it, not about the
  // fingertips, so the TCP swings by about the grip's distance times the tilt (the operator's
  // nods 2-3 cm, the training page's weaker mouse hand 7.5 cm). No limit on the last joint: with
  // the gripper down the wrist is near its singularity (joint 6 near 0), and a tilt turns joints
  // 5 and 7 against each other by up to 70 deg without the tool spinning.
  double point_max_translation_m = 0.10;
  // Lift twice / tap twice: two pins up (down) in one motion, without a rest between them.
  // Each excursion counts when it passes out_ratio of the largest and the path came back within
  // in_ratio of it before (hysteresis); depths, tilt and drift limits are the pin's.
  double double_pin_min_duration_s = 0.4;
  double double_pin_max_duration_s = 4.0;
  double double_pin_out_ratio = 0.6;
  double double_pin_in_ratio = 0.3;
  // Wiggle: the last joint turns back and forth through its start, at least min_lobes times
  // past wiggle_min_angle_rad on alternating sides (a twist goes one way only); TCP nearly still.
  double wiggle_min_duration_s = 0.5;
  double wiggle_max_duration_s = 4.0;
  double wiggle_min_angle_rad = 0.17;           // 10 deg each side
  double wiggle_max_angle_rad = 1.6;            // 90 deg
  int wiggle_min_lobes = 3;
  double wiggle_max_return_rad = 0.15;          // |q_end - q_start|

  // "Almost a gesture": every criterion within these factors of its limit.
  double near_min_factor = 0.3;                 // value >= factor * minimum
  double near_max_factor = 2.5;                 // value <= factor * maximum

  template <class V>
  void describe(V& v) {
    using fields::kInf;
    v("velocity_filter_tau_s", velocity_filter_tau_s, {.unit = "s", .min = 0, .max = 1, .doc = "time constant of each of the two cascaded low-passes on TCP speed"});
    v("standstill_enter_speed_mps", standstill_enter_speed_mps, {.unit = "m/s", .min = 0, .min_open = true, .max = 1, .doc = "below this TCP speed (and the rate below) the arm may be at rest"});
    v("standstill_enter_rate_radps", standstill_enter_rate_radps, {.unit = "rad/s", .min = 0, .min_open = true, .max = 10, .doc = "below this rotation rate the arm may be at rest"});
    v("standstill_min_duration_s", standstill_min_duration_s, {.unit = "s", .min = 0, .min_open = true, .max = 10, .doc = "rest this long is a standstill (ends a gesture)"});
    v("standstill_leave_speed_mps", standstill_leave_speed_mps, {.unit = "m/s", .min = 0, .min_open = true, .max = 1, .doc = "above this TCP speed the arm moves (hysteresis: >= enter speed)"});
    v("standstill_leave_rate_radps", standstill_leave_rate_radps, {.unit = "rad/s", .min = 0, .min_open = true, .max = 10, .doc = "above this rotation rate the arm moves (>= enter rate)"});
    v("standstill_pose_window_s", standstill_pose_window_s, {.unit = "s", .min = 0, .min_open = true, .max = 10, .doc = "averaging window of the standstill pose"});
    v("end_rest_duration_s", end_rest_duration_s, {.unit = "s", .min = 0, .min_open = true, .max = 10, .doc = "a rest this long back at the motion's start pose ends the motion (gesture end), whatever the velocity filter says"});
    v("end_rest_smoothing_s", end_rest_smoothing_s, {.unit = "s", .min = 0, .min_open = true, .max = 1, .doc = "moving-average window of the path used to find that rest (averages out tremor)"});
    v("end_rest_radius_m", end_rest_radius_m, {.unit = "m", .min = 0, .min_open = true, .max = 0.1, .doc = "the smoothed TCP position stays within this of the rest's mean"});
    v("end_rest_angle_rad", end_rest_angle_rad, {.unit = "rad", .min = 0, .min_open = true, .max = 1, .doc = "the last joint and the tool axis stay within this of the rest's mean"});
    v("end_home_ratio", end_home_ratio, {.min = 0, .max = 1, .doc = "back at the start pose: offset from it <= ratio * the motion's largest excursion (position, last joint, tool axis; at least twice the rest radius/angle)"});
    v("merge_max_pause_s", merge_max_pause_s, {.unit = "s", .min = 0, .max = 10, .doc = "a motion that ended away from its start and the next one, begun within this pause, are also classified as one (a slow pin's turning point is not its end); 0 = never"});
    v("buffer_period_s", buffer_period_s, {.unit = "s", .min = 1e-4, .max = 1, .doc = "decimation of the stored path"});
    v("preroll_s", preroll_s, {.unit = "s", .min = 0, .max = 5, .doc = "path kept from before the motion was detected"});
    v("max_segment_duration_s", max_segment_duration_s, {.unit = "s", .min = 0, .min_open = true, .max = 600, .doc = "longer motions are plain guiding"});
    v("pin_min_duration_s", pin_min_duration_s, {.unit = "s", .min = 0, .doc = "shortest pin"});
    v("pin_max_duration_s", pin_max_duration_s, {.unit = "s", .min = 0, .min_open = true, .doc = "longest pin"});
    v("pin_min_depth_m", pin_min_depth_m, {.unit = "m", .min = 0, .min_open = true, .doc = "smallest pin depth"});
    v("pin_max_depth_m", pin_max_depth_m, {.unit = "m", .min = 0, .min_open = true, .doc = "largest pin depth"});
    v("pin_max_lateral_ratio", pin_max_lateral_ratio, {.min = 0, .doc = "horizontal excursion / depth"});
    v("pin_max_overshoot_ratio", pin_max_overshoot_ratio, {.min = 0, .doc = "travel the other way / depth"});
    v("pin_max_return_ratio", pin_max_return_ratio, {.min = 0, .doc = "|end - start| / depth"});
    v("pin_max_twist_rad", pin_max_twist_rad, {.unit = "rad", .min = 0, .doc = "last-joint excursion during a pin"});
    v("pin_max_tilt_rad", pin_max_tilt_rad, {.unit = "rad", .min = 0, .doc = "tool-axis tilt during a pin"});
    v("pin_stir_min_fraction", pin_stir_min_fraction, {.min = 0, .max = 1, .doc = "a pin too small to leave the standstill is a near miss from this fraction of pin_min_depth_m"});
    v("twist_min_duration_s", twist_min_duration_s, {.unit = "s", .min = 0, .doc = "shortest twist"});
    v("twist_max_duration_s", twist_max_duration_s, {.unit = "s", .min = 0, .min_open = true, .doc = "longest twist"});
    v("twist_min_angle_rad", twist_min_angle_rad, {.unit = "rad", .min = 0, .min_open = true, .doc = "smallest twist angle"});
    v("twist_max_angle_rad", twist_max_angle_rad, {.unit = "rad", .min = 0, .min_open = true, .doc = "largest twist angle"});
    v("twist_max_return_ratio", twist_max_return_ratio, {.min = 0, .doc = "|q_end - q_start| / angle"});
    v("twist_max_opposite_ratio", twist_max_opposite_ratio, {.min = 0, .doc = "excursion the other way / angle"});
    v("twist_max_translation_m", twist_max_translation_m, {.unit = "m", .min = 0, .doc = "TCP travel during a twist"});
    v("twist_max_tilt_rad", twist_max_tilt_rad, {.unit = "rad", .min = 0, .doc = "tool-axis tilt during a twist"});
    v("twist_sign", twist_sign, {.min = -1, .max = 1, .doc = "+1: a positive last-joint rotation is twist_cw (gripper down, seen from above); -1 flips"});
    v("circle_min_duration_s", circle_min_duration_s, {.unit = "s", .min = 0, .doc = "shortest circle"});
    v("circle_max_duration_s", circle_max_duration_s, {.unit = "s", .min = 0, .min_open = true, .doc = "longest circle"});
    v("circle_min_radius_m", circle_min_radius_m, {.unit = "m", .min = 0, .min_open = true, .doc = "smallest circle radius"});
    v("circle_max_radius_m", circle_max_radius_m, {.unit = "m", .min = 0, .min_open = true, .doc = "largest circle radius"});
    v("circle_min_coverage_rad", circle_min_coverage_rad, {.unit = "rad", .min = 0, .min_open = true, .doc = "least angle swept about the fitted centre"});
    v("circle_max_coverage_rad", circle_max_coverage_rad, {.unit = "rad", .min = 0, .min_open = true, .doc = "largest angle swept"});
    v("circle_max_closure_ratio", circle_max_closure_ratio, {.min = 0, .doc = "horizontal |end - start| / radius"});
    v("circle_max_fit_rms_ratio", circle_max_fit_rms_ratio, {.min = 0, .doc = "RMS distance from the fitted circle / radius"});
    v("circle_max_vertical_ratio", circle_max_vertical_ratio, {.min = 0, .doc = "vertical extent / radius"});
    v("point_min_duration_s", point_min_duration_s, {.unit = "s", .min = 0, .doc = "shortest point (nod of the tool axis)"});
    v("point_max_duration_s", point_max_duration_s, {.unit = "s", .min = 0, .min_open = true, .doc = "longest point"});
    v("point_min_tilt_rad", point_min_tilt_rad, {.unit = "rad", .min = 0, .min_open = true, .doc = "smallest nod: tool-axis tilt (above pin_max_tilt_rad and twist_max_tilt_rad)"});
    v("point_max_tilt_rad", point_max_tilt_rad, {.unit = "rad", .min = 0, .min_open = true, .max = 3.2, .doc = "largest nod"});
    v("point_max_return_ratio", point_max_return_ratio, {.min = 0, .doc = "tool-axis angle between end and start / tilt"});
    v("point_max_translation_m", point_max_translation_m, {.unit = "m", .min = 0, .doc = "TCP travel during a point"});
    v("double_pin_min_duration_s", double_pin_min_duration_s, {.unit = "s", .min = 0, .doc = "shortest lift twice / tap twice"});
    v("double_pin_max_duration_s", double_pin_max_duration_s, {.unit = "s", .min = 0, .min_open = true, .doc = "longest lift twice / tap twice"});
    v("double_pin_out_ratio", double_pin_out_ratio, {.min = 0, .min_open = true, .max = 1, .doc = "an excursion counts when it passes this share of the largest one"});
    v("double_pin_in_ratio", double_pin_in_ratio, {.min = 0, .max = 1, .doc = "... after the path came back within this share of it"});
    v("wiggle_min_duration_s", wiggle_min_duration_s, {.unit = "s", .min = 0, .doc = "shortest wiggle"});
    v("wiggle_max_duration_s", wiggle_max_duration_s, {.unit = "s", .min = 0, .min_open = true, .doc = "longest wiggle"});
    v("wiggle_min_angle_rad", wiggle_min_angle_rad, {.unit = "rad", .min = 0, .min_open = true, .doc = "a lobe of a wiggle turns the last joint at least this far from its start"});
    v("wiggle_max_angle_rad", wiggle_max_angle_rad, {.unit = "rad", .min = 0, .min_open = true, .doc = "largest last-joint excursion of a wiggle"});
    v("wiggle_min_lobes", wiggle_min_lobes, {.min = 2, .max = 20, .doc = "lobes on alternating sides of the start (3: there, back past the start, there again)"});
    v("wiggle_max_return_rad", wiggle_max_return_rad, {.unit = "rad", .min = 0, .doc = "|last joint at the end - at the start|"});
    v("near_min_factor", near_min_factor, {.min = 0, .min_open = true, .max = 1, .doc = "'almost a gesture' (rejected, not guiding): value >= factor * minimum"});
    v("near_max_factor", near_max_factor, {.min = 1, .doc = "'almost a gesture': value <= factor * maximum"});
  }
};

// Checks ranges and consistency (e.g. leave thresholds above enter thresholds).
Expected<RecognizerConfig> validated(const RecognizerConfig& c);
// Reads a JSON object of overrides; unknown keys and wrong types are errors naming the key.
Expected<RecognizerConfig> recognizer_config_from_json(const nlohmann::json& j, RecognizerConfig base = {});
nlohmann::json to_json(const RecognizerConfig& c);

// Features of one motion segment, relative to the standstill before it. All are computed for
// every segment, whatever its verdict.
struct GestureFeatures {
  double duration_s = 0;
  double depth_m = 0;              // lowest point below the start
  double height_m = 0;             // highest point above the start
  double lateral_m = 0;            // largest horizontal distance from the start
  double translation_m = 0;        // largest 3D distance from the start
  double net_displacement_m = 0;   // |end - start|
  double tilt_rad = 0;             // largest angle of the tool z axis from its start direction
  double twist_rad = 0;            // signed largest last-joint excursion (+: clockwise)
  double twist_opposite_rad = 0;   // largest excursion the other way (>= 0)
  double twist_return_rad = 0;     // |q_end - q_start|
  double circle_radius_m = 0;      // horizontal least-squares circle
  Eigen::Vector3d circle_center_world = Eigen::Vector3d::Zero();
  double circle_coverage_rad = 0;  // signed angle swept about the centre (+: counter-clockwise from above)
  double circle_fit_rms_m = 0;
  double circle_closure_m = 0;     // horizontal |end - start|
  double vertical_extent_m = 0;
  double tilt_return_rad = 0;      // tool-axis angle between the standstills after and before
  int dips = 0;                    // excursions below the start (double_pin_* hysteresis)
  int humps = 0;                   // ... above it
  int twist_lobes = 0;             // last-joint excursions past wiggle_min_angle_rad, alternating sides
  int path_points = 0;
  bool truncated = false;          // longer than max_segment_duration_s
};

struct GestureEvent {
  SegmentVerdict verdict = SegmentVerdict::Guiding;
  GestureKind kind = GestureKind::Guiding;  // the gesture (or the one nearly made)
  double t_start = 0;                       // motion began (last standstill sample)
  double t_end = 0;                         // motion ended (first sample of the next standstill)
  double t_detected = 0;                    // when the standstill after it was confirmed
  Eigen::Isometry3d X_world_tcp_before = Eigen::Isometry3d::Identity();  // standstill pose before
  double q_last_before = 0;
  Eigen::Isometry3d X_world_tcp_after = Eigen::Isometry3d::Identity();
  GestureFeatures features;
  double confidence = 0;  // [0.5, 1] for a gesture, [0, 0.5) when rejected; 0 for guiding
  std::string reason;     // for Rejected (and truncated guiding): why
};

nlohmann::json to_json(const GestureEvent& e);

class GestureRecognizer {
 public:
  // Classifies the gestures in `gestures` (the paper's five by default). Throws std::invalid_argument.
  explicit GestureRecognizer(const RecognizerConfig& config = {}, GestureSet gestures = GestureSet::classic());

  // Feeds one sample; returns the segments that ended with it (usually none, at most one).
  // Throws std::invalid_argument if t does not increase or the input is not finite.
  std::vector<GestureEvent> push(const MotionSample& s);
  // Ends the stream: a motion still running is reported as guiding.
  std::vector<GestureEvent> finish();
  void reset();

  bool in_standstill() const { return state_ == State::Standstill; }
  // Filtered speeds of the last sample (for feedback and plots).
  double speed() const { return speed_; }
  double rate() const { return rate_; }
  const RecognizerConfig& config() const { return config_; }
  GestureSet gestures() const { return gestures_; }

  struct PathPoint {
    double t;
    Eigen::Vector3d p;
    Eigen::Vector3d z_axis;
    double q_last;
  };

  // A mean pose over the recent quiet samples (mean, then exponential once the window is full).
  struct PoseMean {
    double t_first = 0;
    int n = 0;
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    double q_last = 0;
    void reset() { n = 0; }
    void add(const MotionSample& s, double dt, double window);
    Eigen::Isometry3d pose() const;
  };

 private:
  enum class State { Unknown, Standstill, Motion };

  void store_point(const MotionSample& s, bool force);
  // Smoothed path and the rest back home (the path-based end of a motion); true: it ended.
  bool track_rest(const MotionSample& s);
  void enter_standstill(const MotionSample& s, const PoseMean& after);
  // Classifies segment_[first, n) against the standstill `before` that ended at t_start.
  GestureEvent classify(double t_end, double t_detected, int first, int n, const PoseMean& before, double t_start) const;
  // The event for the motion that just ended (with its predecessor, if that makes a gesture).
  GestureEvent end_motion(double t_end, double t_detected, int n);
  bool is_home(const Eigen::Vector3d& p, double q, const Eigen::Vector3d& z, const PoseMean& ref, double exc_p, double exc_q,
               double exc_tilt) const;
  // A motion too small and slow to leave the standstill (below the leave speed, often below the
  // enter speed too): tracked from the sample where the TCP is end_rest_radius_m away from the
  // standstill's pose until it rests again (within that radius for standstill_min_duration_s);
  // when it is a pin in all but its depth (a first-time trainee's 6 mm pin), it is reported as
  // that pin, rejected, with its depth (never a gesture).
  std::optional<GestureEvent> track_stir(const MotionSample& s, bool quiet);

  struct Stir {
    bool active = false;
    double t_start = 0, t_rest = 0;  // began; the TCP has been within end_rest_radius_m of rest_p since t_rest
    Eigen::Vector3d rest_p = Eigen::Vector3d::Zero();
    PoseMean calm;                   // the standstill's pose when the TCP was last close to it
    bool has_calm = false;
    PoseMean before;
    Eigen::Vector3d z_axis0 = Eigen::Vector3d::UnitZ();
    double z_min = 0, z_max = 0, lateral = 0, twist = 0, tilt = 0;
  };
  RecognizerConfig config_;
  GestureSet gestures_;
  State state_ = State::Unknown;
  bool has_prev_ = false;
  MotionSample prev_;
  Eigen::Vector3d v1_ = Eigen::Vector3d::Zero(), v2_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d w1_ = Eigen::Vector3d::Zero(), w2_ = Eigen::Vector3d::Zero();
  double speed_ = 0, rate_ = 0;
  Stir stir_;

  bool quiet_run_ = false;
  double quiet_start_ = 0;
  double last_quiet_t_ = 0;
  PoseMean standstill_;  // the current (or last) standstill's pose
  PoseMean after_;       // candidate standstill after a motion
  PoseMean before_;      // the standstill the current motion started from

  // Pre-roll ring (during standstill) and the segment buffer (during motion); fixed capacity.
  std::vector<PathPoint> preroll_;
  int preroll_head_ = 0, preroll_size_ = 0;
  std::vector<PathPoint> segment_;
  int segment_size_ = 0;
  int points_at_quiet_ = 0;
  double last_store_t_ = -1e300;
  double segment_t_start_ = 0;
  bool truncated_ = false;

  // Path smoothing ring (decimated to buffer_period_s) and the current rest candidate.
  std::vector<PathPoint> smooth_;
  int smooth_head_ = 0, smooth_size_ = 0;
  double last_smooth_t_ = -1e300;
  int rest_n_ = 0;                 // smoothed points in the rest candidate
  double rest_t0_ = 0;             // time of its first smoothed point
  int rest_points_ = 0;            // segment points stored when it began
  Eigen::Vector3d rest_p_ = Eigen::Vector3d::Zero(), rest_z_ = Eigen::Vector3d::UnitZ();
  double rest_q_ = 0;
  PoseMean rest_;                  // pose of the samples since it began
  double exc_p_ = 0, exc_q_ = 0, exc_tilt_ = 0;  // largest smoothed excursion from before_

  // Merge of a motion that ended away from its start with the next one (segment_[0, merge_first_)).
  bool merge_pending_ = false;     // the last motion ended away; its points are kept
  bool merging_ = false;           // the current motion has such a predecessor
  int merge_n_ = 0, merge_first_ = 0;
  double merge_t_start_ = 0, merge_t_end_ = 0;
  PoseMean merge_before_;
  double mexc_p_ = 0, mexc_q_ = 0, mexc_tilt_ = 0;  // excursions from merge_before_
};

}  // namespace ersa
