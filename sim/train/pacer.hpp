// Pacing a fixed-step simulation to wall-clock time: how many physics steps are due now. When the
// loop falls behind it catches up with up to max_catch_up_s of steps at once; a larger backlog is
// dropped (simulated time then runs slower than the wall clock) and counted, so the page can say
// the server cannot keep up. Pure arithmetic on times given by the caller: testable without a clock.
#pragma once

#include <cstdint>

namespace ersa::train {

struct PacerConfig {
  double max_catch_up_s = 0.10;  // steps made at once after a stall, at most
  double behind_report_s = 0.05; // lagging more than this after a batch counts as "behind"
};

class Pacer {
 public:
  Pacer(double dt, PacerConfig config = {}) : dt_(dt), cfg_(config) {}

  // Starts at wall time `wall` (s) with simulated time `sim`.
  void start(double wall, double sim);
  // Steps due at wall time `wall` given the simulated time now. Sets behind() when the backlog is
  // larger than one batch can make up.
  std::int64_t steps_due(double wall, double sim);
  // The simulation paused (a blocking program run paced by its own observer): re-anchor.
  void resync(double wall, double sim) { start(wall, sim); }

  // How far simulated time is ahead of the wall clock (s; negative: behind).
  double ahead(double wall, double sim) const { return sim - (sim0_ + (wall - wall0_)); }

  bool behind() const { return behind_; }
  std::int64_t dropped_batches() const { return dropped_; }
  double lag_s() const { return lag_; }

 private:
  double dt_;
  PacerConfig cfg_;
  double wall0_ = 0, sim0_ = 0, lag_ = 0;
  bool behind_ = false;
  std::int64_t dropped_ = 0;
};

}  // namespace ersa::train
