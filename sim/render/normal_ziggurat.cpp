#include "render/normal_ziggurat.hpp"

namespace ersa::render {

ZigguratNormal::ZigguratNormal() {
  // 256 layers of equal area v under f(x) = exp(-x^2/2) on x >= 0 (Marsaglia & Tsang's constants
  // for 256 layers): the base layer is the rectangle [0, R] x [0, f(R)] plus the tail beyond R.
  r_ = 3.6541528853610088;
  const double v = 0.00492867323399;
  auto f = [](double x) { return std::exp(-0.5 * x * x); };
  x_[0] = v / f(r_);
  x_[1] = r_;
  for (int i = 1; i < kLayers - 1; ++i)
    x_[static_cast<std::size_t>(i) + 1] = std::sqrt(-2.0 * std::log(v / x_[static_cast<std::size_t>(i)] + f(x_[static_cast<std::size_t>(i)])));
  x_[kLayers] = 0.0;
  for (int i = 0; i <= kLayers; ++i) f_[static_cast<std::size_t>(i)] = f(x_[static_cast<std::size_t>(i)]);
  f_[0] = f(r_);  // the base's "height" is f(R); its pseudo-width x_[0] makes its area v
  for (std::size_t i = 0; i < kLayers; ++i) {
    k_[i] = static_cast<std::int64_t>(std::floor(0x1.0p52 * (x_[i + 1] / x_[i])));
    w_[i] = x_[i] * 0x1.0p-52;
  }
}

const ZigguratNormal& ZigguratNormal::instance() {
  static const ZigguratNormal z;
  return z;
}

}  // namespace ersa::render
