// Everything random in a study is a pure function of (base seed, participant number), so any
// shard, rerun or machine computes the same participant the same way.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace ersa::batch {

// One splitmix64 output for the given state (Steele, Lea & Flood 2014; the reference mixer).
inline std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

inline std::uint64_t fnv1a64(std::string_view s) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

// The k-th value of the splitmix64 sequence started at base_seed (k = 1, 2, ...), cut to 31 bits
// so that it fits any integer type the subcommands parse a --seed into.
inline std::uint64_t stream_value(std::uint64_t base_seed, std::uint64_t k) {
  return splitmix64(base_seed + (k - 1) * 0x9E3779B97F4A7C15ull) >> 33;
}

// Participant p (1-based) teaches with this seed.
inline std::uint64_t participant_seed(std::uint64_t base_seed, int p) {
  return stream_value(base_seed, static_cast<std::uint64_t>(p));
}

// The test run's seed: shared by all participants (same test for everyone, as in a real study)
// or drawn per participant from a second stream.
inline std::uint64_t test_seed(std::uint64_t base_seed, int p, bool shared) {
  const std::uint64_t stream = splitmix64(base_seed ^ 0x7465737473656564ull);  // "testseed"
  return stream_value(stream, shared ? 1 : static_cast<std::uint64_t>(p));
}

// A uniform double in [0, 1) from a 64-bit value (53 high bits).
inline double unit_double(std::uint64_t x) { return static_cast<double>(x >> 11) * 0x1.0p-53; }

// Which profile participant p (1-based) gets, for `n` participants and these weights.
// quota: smooth weighted round-robin, so every prefix of the study is as close to the weights
// as integers allow (6 participants, 2 equal weights -> 3 + 3, alternating).
// random: drawn from the participant's seed by weight.
int assign_profile(const std::vector<double>& weights, int p, std::uint64_t base_seed, bool quota);

// Draws for a parameter distribution from a per-participant, per-key stream.
double draw_uniform(std::uint64_t seed, std::string_view key, double lo, double hi);
double draw_normal(std::uint64_t seed, std::string_view key, double mean, double sd);
std::size_t draw_index(std::uint64_t seed, std::string_view key, std::size_t n);

}  // namespace ersa::batch
