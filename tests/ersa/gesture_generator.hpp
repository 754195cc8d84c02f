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

class GestureGenerator {
 public:
  explicit GestureGenerator(std::uint64_t seed, GeneratorConfig config = {});

  // A standstill, one gesture of `kind` (Guiding: one ordinary guiding action), a standstill.
  Trajectory gesture(GestureKind kind);
  // Ordinary guiding (reaches, chained reaches, small adjustments, wrist alignment, slow
  // fine positioning, pauses) for at least `duration_s`; no gestures.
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
