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

// Appends the gesture at the path's end position. A circle is drawn about `circle_center` (xy;
// its z is ignored: the circle stays at the hand's height); other kinds ignore it. `botch` makes
// a deliberately failed attempt.
PerformedGesture append_gesture(HandPath& path, GestureKind kind, const GestureStyle& style, Rng& rng,
                                const Eigen::Vector3d& circle_center, bool botch = false);

}  // namespace ersa::op
