// The Intel RealSense D435 depth error model applied to an ideal rendered depth image.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>

namespace ersa::render {

struct D435DepthModel {
  double min_range_m = 0.11;   // closer surfaces are invalid (0), as on the device
  double max_range_m = 10.0;   // farther surfaces are invalid (0)
  double subpixel = 0.08;      // Intel's subpixel RMS s (0.05-0.1; 0.08 a good default)
  double baseline_m = 0.050;   // stereo baseline B
  bool noise = true;           // false: only the range limits
};

// Intel's RMS depth error, RMS = Z^2 * s / (f_px * B), in metres for z in metres (equivalent to
// RMS(mm) = Z(mm)^2 * s / (f_px * B_mm)). f_px is the depth camera's focal length in pixels.
double d435_depth_rms(double z_m, double f_px, const D435DepthModel& model = {});

// Applies range limits to the ideal depth (CV_32FC1, metres, 0 = nothing) and adds zero-mean
// Gaussian noise with the RMS above, independently per pixel: one ziggurat normal per valid pixel
// in row-major order from xoshiro256++(seed) (render/normal_ziggurat.hpp; our own code, so the
// bits do not depend on the standard library). Invalid pixels stay 0 and draw nothing; a noisy
// value that leaves the range is set invalid too.
cv::Mat apply_d435_depth_model(const cv::Mat& ideal_depth_m, double f_px, std::uint64_t seed,
                               const D435DepthModel& model = {});
// The same into `out` (reused when its size fits; `out` may be `ideal_depth_m` itself: in place).
void apply_d435_depth_model(const cv::Mat& ideal_depth_m, double f_px, std::uint64_t seed, const D435DepthModel& model,
                            cv::Mat& out);

}  // namespace ersa::render
