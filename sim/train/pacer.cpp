#include "train/pacer.hpp"

#include <cmath>

namespace ersa::train {

void Pacer::start(double wall, double sim) {
  wall0_ = wall;
  sim0_ = sim;
  lag_ = 0;
  behind_ = false;
}

std::int64_t Pacer::steps_due(double wall, double sim) {
  const double target = sim0_ + (wall - wall0_);
  lag_ = target - sim;
  if (lag_ <= 0) {
    behind_ = false;
    return 0;
  }
  if (lag_ > cfg_.max_catch_up_s) {
    // Give up on the backlog beyond one batch: simulated time slips against the wall clock.
    ++dropped_;
    behind_ = true;
    sim0_ -= lag_ - cfg_.max_catch_up_s;
    lag_ = cfg_.max_catch_up_s;
  } else {
    behind_ = lag_ > cfg_.behind_report_s;
  }
  return static_cast<std::int64_t>(std::floor(lag_ / dt_ + 1e-9));
}

}  // namespace ersa::train
