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
};

// The amplitude and duration windows of each kind for a recognizer configuration.
struct GestureLimits {
  double pin_depth[2], pin_time_each_way[2];
  double twist_angle[2], twist_time_each_way[2];
  double circle_radius[2], circle_time[2], circle_turns[2];
  double botch_pin_depth[2], botch_twist_angle[2], botch_circle_turns[2];
};
GestureLimits gesture_limits(const RecognizerConfig& recognizer, const GestureMargins& margins = {});

// Appends the gesture at the path's end position. A circle is drawn about `circle_center` (xy;
// its z is ignored: the circle stays at the hand's height); other kinds ignore it. `botch` makes
// a deliberately failed attempt.
PerformedGesture append_gesture(HandPath& path, GestureKind kind, const GestureStyle& style, Rng& rng,
                                const Eigen::Vector3d& circle_center, bool botch = false,
                                const GestureLimits& limits = gesture_limits(RecognizerConfig{}));

}  // namespace ersa::op
