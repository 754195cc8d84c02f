// The D435 noise against its closed-form model: the ziggurat normals are N(0, 1) (moments, tail
// masses, Kolmogorov-Smirnov against Phi), and the noisy depth has mean z, RMS k z^2 and the
// dropout rate Phi's tails give at the range limits. Tolerances are 5 standard errors of each
// statistic, so a correct generator fails with probability well below 1e-5 per check (and the
// seeds are fixed: the outcome is the same every run).
#include "render/camera.hpp"
#include "render/depth_model.hpp"
#include "render/normal_ziggurat.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

using namespace ersa::render;

namespace {

double phi(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

// Kolmogorov-Smirnov distance between the sample's empirical CDF and Phi.
double ks_distance(std::vector<double> xs) {
  std::sort(xs.begin(), xs.end());
  const double n = static_cast<double>(xs.size());
  double d = 0.0;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    const double F = phi(xs[i]);
    d = std::max({d, F - static_cast<double>(i) / n, static_cast<double>(i + 1) / n - F});
  }
  return d;
}

// 5 standard errors of a fraction p estimated from n samples.
double fraction_tolerance(double p, double n) { return 5.0 * std::sqrt(p * (1.0 - p) / n); }

struct NoiseStats {
  double mean = 0, sd = 0, lag1 = 0;
  std::size_t valid = 0, total = 0;
  std::vector<double> normalised;  // (noisy - z) / (k z^2) of valid pixels
};

NoiseStats noise_stats(double z, std::uint64_t seed, const D435DepthModel& m = {}) {
  const CameraIntrinsics K = d435_depth_640x480();
  const cv::Mat ideal(K.height, K.width, CV_32FC1, cv::Scalar(static_cast<float>(z)));
  const cv::Mat noisy = apply_d435_depth_model(ideal, K.fx, seed, m);
  const double zf = ideal.at<float>(0, 0);  // the float the model saw
  const double rms = d435_depth_rms(zf, K.fx, m);
  NoiseStats s;
  s.total = ideal.total();
  double sum = 0, ss = 0, lag = 0, prev = 0;
  bool have_prev = false;
  for (int r = 0; r < noisy.rows; ++r)
    for (int c = 0; c < noisy.cols; ++c) {
      const float v = noisy.at<float>(r, c);
      if (v == 0.0f) {
        have_prev = false;
        continue;
      }
      const double e = (static_cast<double>(v) - zf) / rms;
      s.normalised.push_back(e);
      sum += e;
      ss += e * e;
      if (have_prev) lag += e * prev;
      prev = e;
      have_prev = true;
    }
  s.valid = s.normalised.size();
  const double n = static_cast<double>(s.valid);
  s.mean = sum / n;
  s.sd = std::sqrt(ss / n - s.mean * s.mean);
  s.lag1 = lag / n;
  return s;
}

}  // namespace

TEST(DepthNoise, ZigguratIsStandardNormal) {
  Xoshiro256pp rng(12345);
  const ZigguratNormal& normal = ZigguratNormal::instance();
  const int n = 1'000'000;
  std::vector<double> xs(static_cast<std::size_t>(n));
  double m1 = 0, m2 = 0, m3 = 0, m4 = 0;
  std::array<int, 5> beyond{};  // |x| > 1, 2, 3, 3.65 (the base layer's edge: the tail), 4
  const std::array<double, 5> k = {1.0, 2.0, 3.0, 3.6541528853610088, 4.0};
  for (auto& x : xs) {
    x = normal(rng);
    m1 += x;
    m2 += x * x;
    m3 += x * x * x;
    m4 += x * x * x * x;
    for (std::size_t j = 0; j < k.size(); ++j) beyond[j] += std::abs(x) > k[j];
  }
  const double N = n;
  m1 /= N, m2 /= N, m3 /= N, m4 /= N;
  // Standard errors of the sample moments of N(0, 1): sqrt(1/n), sqrt(2/n), sqrt(15/n), sqrt(96/n).
  EXPECT_NEAR(m1, 0.0, 5.0 * std::sqrt(1.0 / N));
  EXPECT_NEAR(m2, 1.0, 5.0 * std::sqrt(2.0 / N));
  EXPECT_NEAR(m3, 0.0, 5.0 * std::sqrt(15.0 / N));
  EXPECT_NEAR(m4, 3.0, 5.0 * std::sqrt(96.0 / N));
  for (std::size_t j = 0; j < k.size(); ++j) {
    const double p = 2.0 * phi(-k[j]);
    EXPECT_NEAR(beyond[j] / N, p, fraction_tolerance(p, N)) << "P(|x| > " << k[j] << ")";
  }
  // KS: the 1e-5 critical value of sqrt(n) D is about 2.4.
  EXPECT_LT(std::sqrt(N) * ks_distance(xs), 2.4);
}

TEST(DepthNoise, MeanAndRmsFollowIntelFormulaAtEveryDepth) {
  for (const double z : {0.2, 0.5, 1.0, 2.0, 5.0}) {
    SCOPED_TRACE(z);
    const NoiseStats s = noise_stats(z, 100 + static_cast<std::uint64_t>(10 * z));
    ASSERT_EQ(s.valid, s.total);  // far from the range limits nothing drops out
    const double n = static_cast<double>(s.valid);
    // In units of the model's RMS k z^2: mean 0, standard deviation 1 (the float output rounds
    // by at most 3e-8 z, under 2e-4 RMS here).
    EXPECT_NEAR(s.mean, 0.0, 5.0 / std::sqrt(n) + 1e-3);
    EXPECT_NEAR(s.sd, 1.0, 5.0 / std::sqrt(2.0 * n) + 1e-3);
    // Independent per pixel: neighbours in a row are uncorrelated.
    EXPECT_NEAR(s.lag1, 0.0, 5.0 / std::sqrt(n));
    EXPECT_LT(std::sqrt(n) * ks_distance(s.normalised), 2.4);
  }
}

TEST(DepthNoise, DropoutAtRangeLimitsMatchesPhi) {
  const CameraIntrinsics K = d435_depth_640x480();
  const D435DepthModel m;
  // Just inside the minimum range by half an RMS: a noisy value below it drops out, P = Phi(-0.5).
  // (The RMS there is 50 um, so the fixed point z = min + 0.5 k z^2 is found by iteration.)
  double z = m.min_range_m;
  for (int i = 0; i < 20; ++i) z = m.min_range_m + 0.5 * d435_depth_rms(z, K.fx, m);
  {
    const float zf = static_cast<float>(z);
    const double t = (m.min_range_m - zf) / d435_depth_rms(zf, K.fx, m);
    const NoiseStats s = noise_stats(zf, 7, m);
    const double p = phi(t), n = static_cast<double>(s.total);
    EXPECT_NEAR(1.0 - s.valid / n, p, fraction_tolerance(p, n)) << "near limit, t = " << t;
  }
  // One RMS inside the maximum range (RMS 0.42 m at 10 m): P = Phi(-1) beyond it.
  z = m.max_range_m;
  for (int i = 0; i < 50; ++i) z = m.max_range_m - d435_depth_rms(z, K.fx, m);
  {
    const float zf = static_cast<float>(z);
    const double t = (m.max_range_m - zf) / d435_depth_rms(zf, K.fx, m);
    const NoiseStats s = noise_stats(zf, 8, m);
    const double p = phi(-t), n = static_cast<double>(s.total);
    EXPECT_NEAR(1.0 - s.valid / n, p, fraction_tolerance(p, n)) << "far limit, t = " << t;
  }
}

TEST(DepthNoise, OnlyValidPixelsDrawAndSequenceIsRowMajor) {
  // Invalid pixels draw nothing: pixel values of valid pixels do not depend on where the
  // invalid ones are, only on how many valid pixels came before them in row-major order.
  const CameraIntrinsics K = d435_depth_640x480();
  cv::Mat a(K.height, K.width, CV_32FC1, cv::Scalar(0.5f)), b = a.clone();
  b(cv::Rect(0, 0, K.width, 10)).setTo(0.0f);  // the first 10 rows invalid
  const cv::Mat na = apply_d435_depth_model(a, K.fx, 5), nb = apply_d435_depth_model(b, K.fx, 5);
  EXPECT_EQ(cv::countNonZero(nb(cv::Rect(0, 0, K.width, 10))), 0);
  // b's first valid pixel (row 10) got a's first draw (row 0).
  EXPECT_EQ(nb.at<float>(10, 0), na.at<float>(0, 0));
  EXPECT_EQ(nb.at<float>(11, 5), na.at<float>(1, 5));
}
