// Shared helpers for the renderer tests.
#pragma once

#include "render/renderer.hpp"

#include <opencv2/core.hpp>

#include <string>

namespace ersa::render::test {

// One renderer (one OSMesa context) per test binary.
inline Renderer& renderer() {
  static Renderer r;
  return r;
}

inline std::string output_dir(const std::string& sub) { return std::string(ERSA_TEST_OUTPUT_DIR) + "/" + sub; }

inline Eigen::Isometry3d translation(double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

// Centroid (u, v) of pixels whose BGR differs from the background by more than 30 levels in sum.
inline bool foreground_centroid(const cv::Mat& bgr, const cv::Vec3b& background, double& u, double& v,
                                int& count) {
  double su = 0, sv = 0;
  count = 0;
  for (int r = 0; r < bgr.rows; ++r)
    for (int c = 0; c < bgr.cols; ++c) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(r, c);
      const int d = std::abs(p[0] - background[0]) + std::abs(p[1] - background[1]) + std::abs(p[2] - background[2]);
      if (d > 30) {
        su += c;
        sv += r;
        ++count;
      }
    }
  if (count == 0) return false;
  u = su / count;
  v = sv / count;
  return true;
}

}  // namespace ersa::render::test
