#include "render/depth_model.hpp"

#include <cmath>
#include <random>
#include <stdexcept>

namespace ersa::render {
namespace {

// Uniform in (0, 1) from the top 53 bits; never 0, so the log below is finite.
double uniform_open(std::mt19937_64& rng) {
  return (static_cast<double>(rng() >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

}  // namespace

double d435_depth_rms(double z_m, double f_px, const D435DepthModel& model) {
  return z_m * z_m * model.subpixel / (f_px * model.baseline_m);
}

cv::Mat apply_d435_depth_model(const cv::Mat& ideal, double f_px, std::uint64_t seed, const D435DepthModel& model) {
  cv::Mat out;
  apply_d435_depth_model(ideal, f_px, seed, model, out);
  return out;
}

void apply_d435_depth_model(const cv::Mat& ideal, double f_px, std::uint64_t seed, const D435DepthModel& model,
                            cv::Mat& out) {
  if (ideal.type() != CV_32FC1) throw std::invalid_argument("apply_d435_depth_model: need a CV_32FC1 depth image");
  if (!(f_px > 0.0)) throw std::invalid_argument("apply_d435_depth_model: f_px must be positive");
  out.create(ideal.size(), CV_32FC1);  // a no-op when `out` is `ideal` (in place: each pixel is read before it is written)
  std::mt19937_64 rng(seed);
  // Box-Muller gives two normals per pair of uniforms; keep the spare so each pixel uses one.
  bool have_spare = false;
  double spare = 0.0;
  auto normal = [&]() {
    if (have_spare) {
      have_spare = false;
      return spare;
    }
    const double u1 = uniform_open(rng), u2 = uniform_open(rng);
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 6.283185307179586 * u2;
    spare = r * std::sin(a);
    have_spare = true;
    return r * std::cos(a);
  };
  for (int r = 0; r < ideal.rows; ++r) {
    const float* src = ideal.ptr<float>(r);
    float* dst = out.ptr<float>(r);
    for (int c = 0; c < ideal.cols; ++c) {
      const double z = src[c];
      if (!(z >= model.min_range_m && z <= model.max_range_m)) {
        dst[c] = 0.0f;
        continue;
      }
      double zn = z;
      if (model.noise) zn += d435_depth_rms(z, f_px, model) * normal();
      dst[c] = (zn >= model.min_range_m && zn <= model.max_range_m) ? static_cast<float>(zn) : 0.0f;
    }
  }
}

}  // namespace ersa::render
