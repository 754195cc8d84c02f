// Test support: kinematic TCP trajectories (plus the last joint's angle) of each haptic gesture
// and of ordinary guiding, with human-like variation and tremor. Seeded and deterministic.
//
// A trajectory is a nominal hand path (minimum-jerk pieces) plus band-limited tremor (sum of
// sinusoids in tremor_f_min_hz..tremor_f_max_hz) and a slow drift. The tool points down (TCP z
// = -world z) tilted by up to 25 deg; a twist is a rotation about the TCP z axis by the same
// angle as the last joint (positive = clockwise seen from above, the recognizer's convention).
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "ersa/recognizer.hpp"

namespace ersa::testing {

struct GeneratorConfig {
  double rate_hz = 200.0;
  double tremor_scale = 1.0;          // multiplies the nominal tremor (0 = none)
  double tremor_rms_min_m = 0.1e-3;   // nominal per-axis RMS, drawn per trajectory
  double tremor_rms_max_m = 0.3e-3;
  double tremor_f_min_hz = 8.0;
  double tremor_f_max_hz = 12.0;
  double tremor_rot_rms_rad = 0.5e-3;  // rotational tremor at scale 1
  double drift_amplitude_m = 0.3e-3;   // slow wander (0.1-0.5 Hz), scaled like the tremor
  double standstill_min_s = 0.8;
  double standstill_max_s = 1.5;
};

struct Label {
  GestureKind kind = GestureKind::Guiding;
  double t_start = 0;
  double t_end = 0;
};

struct Trajectory {
  std::vector<MotionSample> samples;
  std::vector<Label> labels;  // gestures and guiding actions, in time order
  double duration_s() const { return samples.empty() ? 0.0 : samples.back().t - samples.front().t; }
};

// How the hand's speed varies along one stroke (a pin's way down, a twist's way back, a circle).
//  MinJerk: smooth from rest to rest (the original generator).
//  SineAbrupt: a quick hand. The gesture starts and ends at full speed: a pin is one half-wave
//    of a sine (starts moving at full speed, turns smoothly, arrives at full speed and stops
//    in one sample); a circle turns at constant angular speed; the reach after it starts at
//    full speed.
//  Trapezoid: constant acceleration for the first and last 15 % of each stroke, constant speed
//    between (speed continuous, acceleration jumps).
enum class Profile { MinJerk, SineAbrupt, Trapezoid };
inline constexpr Profile kProfiles[] = {Profile::MinJerk, Profile::SineAbrupt, Profile::Trapezoid};
const char* to_string(Profile p);

// A gesture at an edge of the documented limits (RecognizerConfig defaults), 10 % inside: the
// smallest amplitude (pin depth/height, twist angle, fitted circle radius) with the faster half
// of the usual durations, the largest amplitude with the usual durations, the shortest duration
// (10 % inside in visible duration: a minimum-jerk stroke creeps unseen for its first and last
// 8 %, so its nominal duration is 1/0.84 longer) with the usual amplitudes, or the longest
// duration with amplitudes from the upper half of the usual range. The pairings keep the motion
// faster than the standstill leave speed (25 mm/s): a 12 mm pin in 3 s is slower than the
// hand's drift and cannot be seen by any threshold.
enum class Edge { None, MinAmplitude, MaxAmplitude, MinDuration, MaxDuration };
inline constexpr Edge kEdges[] = {Edge::MinAmplitude, Edge::MaxAmplitude, Edge::MinDuration, Edge::MaxDuration};
const char* to_string(Edge e);

struct GestureOptions {
  Profile profile = Profile::MinJerk;
  Edge edge = Edge::None;
  // < 0: a standstill (standstill_min_s..max_s) and the end of the trial. >= 0: a rest of exactly
  // this long, then at once the next motion (a reach of >= 5 cm with the same profile), then a
  // standstill; the gesture must be found although the next motion follows so soon.
  double rest_after_s = -1.0;
};

class GestureGenerator {
 public:
  explicit GestureGenerator(std::uint64_t seed, GeneratorConfig config = {});

  // A standstill, one gesture of `kind` (Guiding: one ordinary guiding action), a standstill.
  Trajectory gesture(GestureKind kind);
  // The same with another velocity profile, edge and rest (with the defaults: gesture(kind)).
  Trajectory gesture(GestureKind kind, const GestureOptions& options);
  // Ordinary guiding (reaches, chained reaches, reaches that rise and run straight into a
  // descent, small adjustments, wrist alignment, slow fine positioning, pauses; the reaches
  // with all three velocity profiles) for at least `duration_s`; no gestures.
  Trajectory guiding(double duration_s);
  // Gestures of random kinds separated by stretches of guiding and standstills.
  Trajectory session(int gestures, double guiding_between_s);

  const GeneratorConfig& config() const { return config_; }

 private:
  struct Impl;
  GeneratorConfig config_;
  std::mt19937_64 rng_;
};

// The verdicts for one trial: the single accepted gesture, or Guiding if none or several.
GestureKind predicted_kind(const std::vector<GestureEvent>& events);

}  // namespace ersa::testing
