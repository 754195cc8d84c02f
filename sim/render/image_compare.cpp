#include "render/image_compare.hpp"

#include "render/frame_io.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace ersa::render {
namespace {

cv::Mat to_gray(const cv::Mat& m) {
  cv::Mat g;
  if (m.channels() == 1) return m;
  cv::cvtColor(m, g, m.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  return g;
}

std::string fmt(const CompareResult& r) {
  std::ostringstream s;
  s.precision(4);
  s << "rms " << r.rms << ", ssim " << r.ssim << ", differing pixels " << 100.0 * r.bad_fraction << "%";
  return s.str();
}

}  // namespace

double ssim_gray(const cv::Mat& a8, const cv::Mat& b8) {
  cv::Mat a, b;
  a8.convertTo(a, CV_64F);
  b8.convertTo(b, CV_64F);
  const double C1 = std::pow(0.01 * 255.0, 2), C2 = std::pow(0.03 * 255.0, 2);
  const cv::Size win(11, 11);
  const double sigma = 1.5;
  cv::Mat mu_a, mu_b, s_aa, s_bb, s_ab;
  cv::GaussianBlur(a, mu_a, win, sigma, sigma, cv::BORDER_REFLECT);
  cv::GaussianBlur(b, mu_b, win, sigma, sigma, cv::BORDER_REFLECT);
  cv::GaussianBlur(a.mul(a), s_aa, win, sigma, sigma, cv::BORDER_REFLECT);
  cv::GaussianBlur(b.mul(b), s_bb, win, sigma, sigma, cv::BORDER_REFLECT);
  cv::GaussianBlur(a.mul(b), s_ab, win, sigma, sigma, cv::BORDER_REFLECT);
  const cv::Mat mu_aa = mu_a.mul(mu_a), mu_bb = mu_b.mul(mu_b), mu_ab = mu_a.mul(mu_b);
  s_aa -= mu_aa;
  s_bb -= mu_bb;
  s_ab -= mu_ab;
  cv::Mat num = (2.0 * mu_ab + C1).mul(2.0 * s_ab + C2);
  cv::Mat den = (mu_aa + mu_bb + C1).mul(s_aa + s_bb + C2);
  cv::Mat map;
  cv::divide(num, den, map);
  return cv::mean(map)[0];
}

CompareResult compare_images(const cv::Mat& expected, const cv::Mat& actual, const CompareThresholds& t) {
  CompareResult r;
  if (expected.empty() || actual.empty()) {
    r.message = "empty image";
    return r;
  }
  if (expected.size() != actual.size() || expected.type() != actual.type()) {
    std::ostringstream s;
    s << "size/type mismatch: expected " << expected.cols << "x" << expected.rows << " type " << expected.type()
      << ", actual " << actual.cols << "x" << actual.rows << " type " << actual.type();
    r.message = s.str();
    r.ssim = 0.0;
    r.bad_fraction = 1.0;
    return r;
  }
  if (expected.depth() != CV_8U) {
    r.message = "compare_images: 8-bit images only";
    return r;
  }
  cv::Mat diff;
  cv::absdiff(expected, actual, diff);
  cv::Mat diff_d;
  diff.convertTo(diff_d, CV_64F);
  r.rms = std::sqrt(cv::mean(diff_d.mul(diff_d)).dot(cv::Scalar::all(1.0)) / expected.channels());
  cv::Mat max_channel = diff.reshape(1, static_cast<int>(diff.total()));
  cv::reduce(max_channel, max_channel, 1, cv::REDUCE_MAX);
  r.bad_fraction = static_cast<double>(cv::countNonZero(max_channel > t.pixel_tolerance)) /
                   static_cast<double>(diff.total());
  r.ssim = ssim_gray(to_gray(expected), to_gray(actual));
  std::string failed;
  if (r.rms > t.max_rms) failed += " rms>" + std::to_string(t.max_rms);
  if (r.ssim < t.min_ssim) failed += " ssim<" + std::to_string(t.min_ssim);
  if (r.bad_fraction > t.max_bad_fraction) failed += " differing>" + std::to_string(t.max_bad_fraction);
  r.passed = failed.empty();
  r.message = fmt(r) + (r.passed ? "" : "; failed:" + failed);
  return r;
}

CompareResult compare_and_report(const cv::Mat& expected, const cv::Mat& actual, const std::string& out_dir,
                                 const std::string& name, const CompareThresholds& t) {
  CompareResult r = compare_images(expected, actual, t);
  if (r.passed) return r;
  const std::filesystem::path dir(out_dir);
  const std::string pe = (dir / (name + "_expected.png")).string();
  const std::string pa = (dir / (name + "_actual.png")).string();
  const std::string pd = (dir / (name + "_diff.png")).string();
  if (!expected.empty()) write_png(pe, expected);
  if (!actual.empty()) write_png(pa, actual);
  if (!expected.empty() && !actual.empty() && expected.size() == actual.size() && expected.type() == actual.type()) {
    cv::Mat diff;
    cv::absdiff(expected, actual, diff);
    diff.convertTo(diff, diff.type(), t.diff_gain);  // saturates at 255
    write_png(pd, diff);
  }
  r.message += "; wrote " + pe + ", " + pa + ", " + pd;
  return r;
}

CompareResult compare_depth_mm(const cv::Mat& expected, const cv::Mat& actual, const DepthCompareThresholds& t) {
  CompareResult r;
  if (expected.type() != CV_16UC1 || actual.type() != CV_16UC1 || expected.size() != actual.size()) {
    r.message = "compare_depth_mm: need two CV_16UC1 images of one size";
    return r;
  }
  double sum = 0.0;
  std::size_t both = 0, mismatch = 0;
  for (int y = 0; y < expected.rows; ++y) {
    const auto* e = expected.ptr<std::uint16_t>(y);
    const auto* a = actual.ptr<std::uint16_t>(y);
    for (int x = 0; x < expected.cols; ++x) {
      if ((e[x] == 0) != (a[x] == 0)) ++mismatch;
      else if (e[x] != 0) {
        const double d = static_cast<double>(e[x]) - static_cast<double>(a[x]);
        sum += d * d;
        ++both;
      }
    }
  }
  r.rms = both ? std::sqrt(sum / static_cast<double>(both)) : 0.0;
  r.bad_fraction = static_cast<double>(mismatch) / static_cast<double>(expected.total());
  r.ssim = 1.0;  // not used for depth
  r.passed = r.rms <= t.max_rms_mm && r.bad_fraction <= t.max_validity_mismatch;
  std::ostringstream s;
  s << "depth rms " << r.rms << " mm, validity mismatch " << 100.0 * r.bad_fraction << "%"
    << (r.passed ? "" : "; failed");
  r.message = s.str();
  return r;
}

bool update_golden_requested() {
  const char* u = std::getenv("ERSA_UPDATE_GOLDEN");
  return u && std::string(u) == "1";
}

GoldenResult check_golden(const cv::Mat& actual, const std::string& golden_path, const std::string& failure_dir,
                          const CompareThresholds& t) {
  GoldenResult g;
  if (update_golden_requested()) {
    const char* ci = std::getenv("CI");
    if (ci && *ci) {
      g.message = "ERSA_UPDATE_GOLDEN=1 refused: the CI environment variable is set (goldens are never refreshed in CI)";
      return g;
    }
    write_png(golden_path, actual);
    g.passed = true;
    g.updated = true;
    g.message = "updated golden " + golden_path;
    return g;
  }
  const cv::Mat expected = cv::imread(golden_path, cv::IMREAD_UNCHANGED);
  if (expected.empty()) {
    g.message = "golden '" + golden_path + "' missing or unreadable; create it on purpose with ERSA_UPDATE_GOLDEN=1";
    const std::string pa = (std::filesystem::path(failure_dir) /
                            (std::filesystem::path(golden_path).stem().string() + "_actual.png")).string();
    write_png(pa, actual);
    g.message += "; actual written to " + pa;
    return g;
  }
  g.compare = compare_and_report(expected, actual, failure_dir, std::filesystem::path(golden_path).stem().string(), t);
  g.passed = g.compare.passed;
  g.message = golden_path + ": " + g.compare.message;
  return g;
}

}  // namespace ersa::render
