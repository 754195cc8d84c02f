// Standard normal variates by the ziggurat method (Marsaglia & Tsang 2000, with Doornik's 2005
// "ZIGNOR" use of separate bits for the layer and the abscissa), from any 64-bit generator.
// About 99 % of draws take one 64-bit word, a table lookup, a multiply and a compare (no log,
// sqrt or sin/cos). The tables are computed once per process from the closed form; the draws
// depend only on the generator's words, so a seeded generator gives the same bits every run.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

namespace ersa::render {

class ZigguratNormal {
 public:
  static constexpr int kLayers = 256;

  // One N(0, 1) variate; `next` returns uniformly distributed 64-bit words.
  template <class Gen>
  double operator()(Gen& next) const {
    for (;;) {
      const std::uint64_t w = next();
      const auto i = static_cast<std::size_t>(w & 0xFF);  // layer: the low 8 bits
      // Abscissa j / 2^52 in [-1, 1) from the top 53 bits, signed (disjoint from the layer's
      // bits); the rectangle test is an integer compare, the value one multiply.
      const std::int64_t j = static_cast<std::int64_t>(w) >> 11;
      if ((j < 0 ? -j : j) < k_[i]) return static_cast<double>(j) * w_[i];
      if (i == 0) return tail(next, j < 0);
      // The wedge between the layer's rectangle and the curve: accept under the density.
      const double x = static_cast<double>(j) * w_[i];
      if (f_[i + 1] + uniform(next) * (f_[i] - f_[i + 1]) < std::exp(-0.5 * x * x)) return x;
    }
  }

  static const ZigguratNormal& instance();

 private:
  ZigguratNormal();

  template <class Gen>
  static double uniform(Gen& next) {  // (0, 1), never 0
    return (static_cast<double>(static_cast<std::int64_t>(next() >> 11)) + 0.5) * 0x1.0p-53;
  }
  // Beyond the base layer's edge R: Marsaglia's exponential rejection for the normal tail.
  template <class Gen>
  double tail(Gen& next, bool negative) const {
    double x, y;
    do {
      x = -std::log(uniform(next)) / r_;
      y = -std::log(uniform(next));
    } while (y + y < x * x);
    return negative ? -(r_ + x) : r_ + x;
  }

  double r_ = 0.0;                          // the base layer's edge
  std::array<double, kLayers + 1> x_{};     // layer i spans |x| < x_[i]; x_[0] is the base's pseudo-width
  std::array<double, kLayers + 1> f_{};     // exp(-x_i^2 / 2)
  std::array<std::int64_t, kLayers> k_{};   // 2^52 x_[i + 1] / x_[i]: |j| below it is inside the curve
  std::array<double, kLayers> w_{};         // x_[i] / 2^52
};

// xoshiro256++ (Blackman & Vigna 2018) seeded through splitmix64: a fast 64-bit generator whose
// words do not depend on the standard library.
class Xoshiro256pp {
 public:
  explicit Xoshiro256pp(std::uint64_t seed) {
    for (auto& s : s_) {
      seed += 0x9E3779B97F4A7C15ull;
      std::uint64_t z = seed;
      z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
      z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
      s = z ^ (z >> 31);
    }
  }
  std::uint64_t operator()() {
    const std::uint64_t result = rotl(s_[0] + s_[3], 23) + s_[0];
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4];
};

}  // namespace ersa::render
