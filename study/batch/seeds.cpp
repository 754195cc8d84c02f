#include "batch/seeds.hpp"

#include <cmath>

namespace ersa::batch {

int assign_profile(const std::vector<double>& weights, int p, std::uint64_t base_seed, bool quota) {
  double total = 0;
  for (double w : weights) total += w;
  if (!quota) {
    const double u = unit_double(splitmix64(participant_seed(base_seed, p) ^ 0x70726f66696c65ull)) * total;
    double acc = 0;
    for (std::size_t i = 0; i < weights.size(); ++i) {
      acc += weights[i];
      if (u < acc && weights[i] > 0) return static_cast<int>(i);
    }
    for (std::size_t i = weights.size(); i-- > 0;)
      if (weights[i] > 0) return static_cast<int>(i);
    return 0;
  }
  // Smooth weighted round-robin (as in nginx): replaying it from participant 1 is O(p * profiles),
  // cheap for any study size, and needs no state shared between shards.
  std::vector<double> current(weights.size(), 0.0);
  int chosen = 0;
  for (int k = 1; k <= p; ++k) {
    chosen = 0;
    for (std::size_t i = 0; i < weights.size(); ++i) {
      current[i] += weights[i];
      if (current[i] > current[chosen]) chosen = static_cast<int>(i);
    }
    current[chosen] -= total;
  }
  return chosen;
}

namespace {
std::uint64_t key_stream(std::uint64_t seed, std::string_view key, std::uint64_t k) {
  return splitmix64(splitmix64(seed ^ fnv1a64(key)) + k * 0x9E3779B97F4A7C15ull);
}
}  // namespace

double draw_uniform(std::uint64_t seed, std::string_view key, double lo, double hi) {
  return lo + (hi - lo) * unit_double(key_stream(seed, key, 1));
}

double draw_normal(std::uint64_t seed, std::string_view key, double mean, double sd) {
  // Box-Muller with our own uniforms: bit-identical on every standard library.
  const double u1 = 1.0 - unit_double(key_stream(seed, key, 1));  // (0, 1]
  const double u2 = unit_double(key_stream(seed, key, 2));
  return mean + sd * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

std::size_t draw_index(std::uint64_t seed, std::string_view key, std::size_t n) {
  return static_cast<std::size_t>(unit_double(key_stream(seed, key, 1)) * static_cast<double>(n));
}

}  // namespace ersa::batch
