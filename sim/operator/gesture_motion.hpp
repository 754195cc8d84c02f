// How a participant performs each haptic gesture with the hand (amplitude, timing, sloppiness),
// appended to a HandPath. A profile (profile.hpp) gives the spreads; a botched gesture is made
// deliberately outside the recognizer's limits (too shallow, too small a twist, not closed).
#pragma once

#include <string>

#include "ersa/recognizer.hpp"
#include "operator/hand_path.hpp"
#include "operator/random.hpp"

namespace ersa::op {

struct GestureStyle {
  // Means; each draw varies by the *_spread fraction (clamped normal, +-2.5 sd).
  double pin_depth_m = 0.030;
  double pin_time_s = 0.35;        // each way
  double twist_angle_rad = 0.60;   // ~35 deg
  double twist_time_s = 0.40;      // each way
  double circle_radius_m = 0.05;
  double circle_time_s = 2.0;
  double circle_turns = 1.02;
  // The interface gestures (made only when system.interface uses them).
  double point_tilt_rad = 0.65;    // ~37 deg nod of the tool axis
  double point_time_s = 0.45;      // each way
  double double_pin_time_s = 1.3;  // both excursions of a lift twice / tap twice
  double wiggle_angle_rad = 0.45;  // ~26 deg each side
  double wiggle_time_s = 1.6;      // three lobes
  // Of the botched interface gestures, this share is made so that it looks like the paper's
  // gesture it resembles (one lift of a lift twice: a pin up; one lobe of a wiggle: a twist), and
  // is taken for that command; the rest are near misses as for the paper's gestures.
  double confusion_share = 0.5;
  double amplitude_spread = 0.15;  // sd as a fraction of the mean
  double timing_spread = 0.15;
  double sloppiness = 1.0;         // scales lateral bulge, return error, ellipse aspect deviation
  template <class V>
  void describe(V& v) {
    v("pin_depth_m", pin_depth_m, {.unit = "m", .min = 0, .min_open = true, .doc = "mean pin depth (kept inside the recognizer's limits)"});
    v("pin_time_s", pin_time_s, {.unit = "s", .min = 0, .min_open = true, .doc = "mean time of each way of a pin"});
    v("twist_angle_rad", twist_angle_rad, {.unit = "rad", .min = 0, .min_open = true, .doc = "mean twist angle"});
    v("twist_time_s", twist_time_s, {.unit = "s", .min = 0, .min_open = true, .doc = "mean time of each way of a twist"});
    v("circle_radius_m", circle_radius_m, {.unit = "m", .min = 0, .min_open = true, .doc = "mean circle radius"});
    v("circle_time_s", circle_time_s, {.unit = "s", .min = 0, .min_open = true, .doc = "mean time of a circle"});
    v("circle_turns", circle_turns, {.min = 0, .min_open = true, .doc = "mean turns of a circle"});
    v("point_tilt_rad", point_tilt_rad, {.unit = "rad", .min = 0, .min_open = true, .doc = "mean nod of the point gesture"});
    v("point_time_s", point_time_s, {.unit = "s", .min = 0, .min_open = true, .doc = "mean time of each way of a nod"});
    v("double_pin_time_s", double_pin_time_s, {.unit = "s", .min = 0, .min_open = true, .doc = "mean time of a lift twice / tap twice (both excursions)"});
    v("wiggle_angle_rad", wiggle_angle_rad, {.unit = "rad", .min = 0, .min_open = true, .doc = "mean last-joint angle of each lobe of a wiggle"});
    v("wiggle_time_s", wiggle_time_s, {.unit = "s", .min = 0, .min_open = true, .doc = "mean time of a wiggle (three lobes)"});
    v("confusion_share", confusion_share, {.min = 0, .max = 1, .doc = "of the botched interface gestures: the share made like the paper gesture they resemble (taken for its command); the rest are near misses"});
    v("amplitude_spread", amplitude_spread, {.min = 0, .max = 1, .doc = "sd of an amplitude as a fraction of its mean"});
    v("timing_spread", timing_spread, {.min = 0, .max = 1, .doc = "sd of a duration as a fraction of its mean"});
    v("sloppiness", sloppiness, {.min = 0, .max = 10, .doc = "scales lateral bulge, return error, ellipse aspect deviation"});
  }
};

// What was performed (for the intent annotation).
struct PerformedGesture {
  GestureKind kind = GestureKind::Guiding;
  double t_start = 0, t_end = 0;
  double amplitude = 0;  // depth (m), twist angle (rad) or radius (m)
  double duration = 0;
  bool botched = false;
  std::string botch;     // how, when botched
};

// Where a participant's gestures sit relative to the recognizer's limits: a well-made gesture's
// amplitude and duration lie inside [min (1 + inside), max (1 - inside)] of the limits of the
// recognizer configuration it is paired with; a botched one's deciding quantity lies outside,
// at the stated fractions of the minimum. Changing a threshold therefore moves both with it.
struct GestureMargins {
  double inside = 0.4;                     // well-made: 40 % inside each limit
  double inside_coverage = 0.15;           // ... the circle's swept angle (its window is narrow: 300-500 deg)
  double botch_pin_depth[2] = {0.3, 0.6};  // x pin_min_depth_m: too shallow
  double botch_twist_angle[2] = {0.3, 0.54};  // x twist_min_angle_rad: too small
  double botch_circle_coverage[2] = {0.66, 0.82};  // x circle_min_coverage_rad: not closed
  double botch_point_tilt[2] = {0.35, 0.6};  // x point_min_tilt_rad: too small a nod
};

// The amplitude and duration windows of each kind for a recognizer configuration.
struct GestureLimits {
  double pin_depth[2], pin_time_each_way[2];
  double twist_angle[2], twist_time_each_way[2];
  double circle_radius[2], circle_time[2], circle_turns[2];
  double botch_pin_depth[2], botch_twist_angle[2], botch_circle_turns[2];
  double point_tilt[2], point_time_each_way[2], double_pin_time[2], wiggle_angle[2], wiggle_time[2];
  double botch_point_tilt[2];
};
GestureLimits gesture_limits(const RecognizerConfig& recognizer, const GestureMargins& margins = {});

// Appends the gesture at the path's end position. A circle is drawn about `circle_center` (xy;
// its z is ignored: the circle stays at the hand's height); other kinds ignore it. `botch` makes
// a deliberately failed attempt: a near miss, or with `confuse` (interface gestures only) the
// paper gesture it resembles: lift twice -> one lift (pin up), tap twice -> one tap (pin down),
// wiggle -> one lobe (twist); a point has no such look-alike and is a near miss.
PerformedGesture append_gesture(HandPath& path, GestureKind kind, const GestureStyle& style, Rng& rng,
                                const Eigen::Vector3d& circle_center, bool botch = false,
                                const GestureLimits& limits = gesture_limits(RecognizerConfig{}), bool confuse = false);

// The paper gesture an interface gesture is confused with when made halfway (Guiding: none).
GestureKind look_alike(GestureKind kind);

}  // namespace ersa::op
