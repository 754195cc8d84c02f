// Seeded random numbers that are bit-exact across standard libraries: std::mt19937_64 and the top
// 53 bits for uniforms (no std::*_distribution), Box-Muller for normals.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

namespace ersa::op {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : g_(seed) {}
  double uniform() { return static_cast<double>(g_() >> 11) * (1.0 / 9007199254740992.0); }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  bool chance(double p) { return uniform() < p; }
  double normal(double mean = 0.0, double sd = 1.0) {
    const double u1 = 1.0 - uniform(), u2 = uniform();
    return mean + sd * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }
  // Normal clamped to +-k sd (human variability without absurd outliers).
  double spread(double mean, double sd, double k = 2.5) {
    double z = normal();
    z = std::fmax(-k, std::fmin(k, z));
    return mean + sd * z;
  }
  std::uint64_t next() { return g_(); }

 private:
  std::mt19937_64 g_;
};

}  // namespace ersa::op
