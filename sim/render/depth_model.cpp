#include "render/depth_model.hpp"
#include "render/normal_ziggurat.hpp"

#include <cmath>
#include <stdexcept>

namespace ersa::render {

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
  // Each valid pixel in row-major order draws one ziggurat normal from xoshiro256++(seed): about
  // 1 ns where Box-Muller's log, sqrt and sin/cos took 20 (docs/rendering.md).
  Xoshiro256pp rng(seed);
  const ZigguratNormal& normal = ZigguratNormal::instance();
  const double lo = model.min_range_m, hi = model.max_range_m;
  const double k = model.subpixel / (f_px * model.baseline_m);  // RMS = k z^2 (d435_depth_rms)
  for (int r = 0; r < ideal.rows; ++r) {
    const float* src = ideal.ptr<float>(r);
    float* dst = out.ptr<float>(r);
    if (!model.noise) {
      for (int c = 0; c < ideal.cols; ++c) {
        const double z = src[c];
        dst[c] = (z >= lo && z <= hi) ? src[c] : 0.0f;
      }
      continue;
    }
    for (int c = 0; c < ideal.cols; ++c) {
      const double z = src[c];
      if (!(z >= lo && z <= hi)) {
        dst[c] = 0.0f;
        continue;
      }
      const double zn = z + k * z * z * normal(rng);
      dst[c] = (zn >= lo && zn <= hi) ? static_cast<float>(zn) : 0.0f;
    }
  }
}

}  // namespace ersa::render
