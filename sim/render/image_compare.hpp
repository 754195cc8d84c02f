// Image comparison for golden-image tests: RMS difference and SSIM with thresholds; on failure
// writes expected, actual and an amplified difference image for inspection.
#pragma once

#include <opencv2/core.hpp>

#include <string>

namespace ersa::render {

// Defaults and their reasons are in docs/rendering.md ("Comparator").
struct CompareThresholds {
  double max_rms = 2.0;            // RMS of the per-channel difference, 8-bit levels
  double min_ssim = 0.98;          // mean SSIM on grayscale, 11x11 Gaussian window, sigma 1.5
  int pixel_tolerance = 40;        // a pixel "differs" if any channel differs by more than this
  double max_bad_fraction = 0.001; // fraction of differing pixels allowed (catches small moves)
  double diff_gain = 8.0;          // amplification of |expected - actual| in the written image
};

struct CompareResult {
  bool passed = false;
  double rms = 0.0;
  double ssim = 1.0;
  double bad_fraction = 0.0;
  std::string message;  // one line: the numbers and which threshold failed
};

// expected/actual: CV_8UC1, CV_8UC3 (BGR) or CV_8UC4; sizes and types must match (else fails).
CompareResult compare_images(const cv::Mat& expected, const cv::Mat& actual, const CompareThresholds& t = {});

// Mean SSIM of two 8-bit grayscale images (Wang et al. 2004: C1 = (0.01*255)^2, C2 = (0.03*255)^2).
double ssim_gray(const cv::Mat& a_gray8, const cv::Mat& b_gray8);

// compare_images(); on failure writes <out_dir>/<name>_expected.png, _actual.png and _diff.png
// (|difference| x diff_gain, saturated) and appends their paths to the message.
CompareResult compare_and_report(const cv::Mat& expected, const cv::Mat& actual, const std::string& out_dir,
                                 const std::string& name, const CompareThresholds& t = {});

// Depth (CV_16UC1 millimetres, 0 invalid): RMS in mm over pixels valid in both, and the fraction
// of pixels valid in one but not the other.
struct DepthCompareThresholds {
  double max_rms_mm = 2.0;
  double max_validity_mismatch = 0.002;
};
CompareResult compare_depth_mm(const cv::Mat& expected, const cv::Mat& actual, const DepthCompareThresholds& t = {});

// Golden files. ERSA_UPDATE_GOLDEN=1 in the environment rewrites goldens on purpose; it is
// refused when the CI environment variable is set, so CI never refreshes them.
bool update_golden_requested();

struct GoldenResult {
  bool passed = false;
  bool updated = false;  // the golden was (re)written because ERSA_UPDATE_GOLDEN=1
  CompareResult compare;
  std::string message;
};
// Compares `actual` with the PNG at golden_path (8-bit images). A missing golden fails with a
// message telling how to create it. Failure images go to failure_dir.
GoldenResult check_golden(const cv::Mat& actual, const std::string& golden_path, const std::string& failure_dir,
                          const CompareThresholds& t = {});

}  // namespace ersa::render
