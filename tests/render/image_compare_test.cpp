// The comparator passes identical and near-identical images and fails a moved object,
// writing expected, actual and difference images.
#include "render/image_compare.hpp"
#include "test_util.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <iostream>
#include <random>

using namespace ersa::render;
using ersa::render::test::renderer;
using ersa::render::test::translation;

namespace {

cv::Mat scene_with_cube_at(double x) {
  RenderScene s;
  s.add(Primitive::Box, {0.85f, 0.80f, 0.70f, 1.0f}, translation(0.5, 0.0, -0.02), {1.2, 1.0, 0.04});
  s.add(Primitive::Box, {0.1f, 0.25f, 0.9f, 1.0f}, translation(x, 0.05, 0.02), {0.04, 0.04, 0.04});
  return renderer().render_colour(s, d435_colour_640x480(), look_at({0.9, 0.3, 0.6}, {0.5, 0.0, 0.0}));
}

}  // namespace

TEST(ImageCompare, IdenticalImagesPass) {
  const cv::Mat a = scene_with_cube_at(0.5);
  const CompareResult r = compare_images(a, a.clone());
  EXPECT_TRUE(r.passed) << r.message;
  EXPECT_EQ(r.rms, 0.0);
  EXPECT_NEAR(r.ssim, 1.0, 1e-12);
}

TEST(ImageCompare, SmallNoisePasses) {
  const cv::Mat a = scene_with_cube_at(0.5);
  cv::Mat b = a.clone();
  std::mt19937_64 rng(3);
  for (int r = 0; r < b.rows; ++r)
    for (int c = 0; c < b.cols; ++c)
      for (int k = 0; k < 3; ++k) {
        auto& v = b.at<cv::Vec3b>(r, c)[k];
        v = cv::saturate_cast<unsigned char>(v + static_cast<int>(rng() % 3) - 1);  // +-1 level
      }
  const CompareResult res = compare_images(a, b);
  EXPECT_TRUE(res.passed) << res.message;
  std::cout << "+-1 noise: " << res.message << "\n";
}

TEST(ImageCompare, MovedObjectFailsAndWritesThreeImages) {
  const cv::Mat a = scene_with_cube_at(0.5);
  const cv::Mat b = scene_with_cube_at(0.51);  // cube moved by 1 cm
  const std::string dir = test::output_dir("compare-moved");
  std::filesystem::remove_all(dir);
  const CompareResult r = compare_and_report(a, b, dir, "moved_cube");
  EXPECT_FALSE(r.passed) << r.message;
  std::cout << "moved cube: " << r.message << "\n";
  for (const char* suffix : {"_expected.png", "_actual.png", "_diff.png"}) {
    const std::string p = dir + "/moved_cube" + suffix;
    EXPECT_TRUE(std::filesystem::exists(p)) << p;
    EXPECT_FALSE(cv::imread(p).empty()) << p;
  }
  EXPECT_EQ(cv::norm(cv::imread(dir + "/moved_cube_expected.png"), a, cv::NORM_INF), 0.0);
  EXPECT_NE(r.message.find("moved_cube_diff.png"), std::string::npos);
}

TEST(ImageCompare, SizeMismatchFails) {
  const cv::Mat a(10, 10, CV_8UC3, cv::Scalar::all(0)), b(10, 11, CV_8UC3, cv::Scalar::all(0));
  EXPECT_FALSE(compare_images(a, b).passed);
}

TEST(ImageCompare, SsimOracle) {
  // SSIM of an image with itself is 1; with its negative far lower; a constant offset lowers
  // only the luminance term: for uniform images l = (2ab + C1) / (a^2 + b^2 + C1).
  const cv::Mat a(32, 32, CV_8UC1, cv::Scalar(100)), b(32, 32, CV_8UC1, cv::Scalar(120));
  const double C1 = std::pow(0.01 * 255.0, 2);
  EXPECT_NEAR(ssim_gray(a, b), (2.0 * 100 * 120 + C1) / (100.0 * 100 + 120.0 * 120 + C1), 1e-9);
}

TEST(ImageCompare, DepthComparator) {
  cv::Mat a(20, 20, CV_16UC1, cv::Scalar(500)), b = a.clone();
  EXPECT_TRUE(compare_depth_mm(a, b).passed);
  b.at<std::uint16_t>(3, 3) = 0;  // 1 of 400 pixels invalid: 0.25% > 0.2%
  EXPECT_FALSE(compare_depth_mm(a, b).passed);
  b = a + 5;
  EXPECT_FALSE(compare_depth_mm(a, b).passed);
}

TEST(ImageCompare, GoldenUpdateOnlyOnPurposeAndNeverInCi) {
  const std::string dir = test::output_dir("golden-update");
  std::filesystem::remove_all(dir);
  const std::string golden = dir + "/g.png";
  const cv::Mat img = scene_with_cube_at(0.5);
  unsetenv("ERSA_UPDATE_GOLDEN");
  GoldenResult g = check_golden(img, golden, dir + "/fail");
  EXPECT_FALSE(g.passed);  // missing golden is a failure, not a silent creation
  EXPECT_FALSE(std::filesystem::exists(golden));

  const char* ci_before = std::getenv("CI");
  const std::string ci_saved = ci_before ? ci_before : "";
  setenv("ERSA_UPDATE_GOLDEN", "1", 1);
  setenv("CI", "true", 1);
  g = check_golden(img, golden, dir + "/fail");
  EXPECT_FALSE(g.passed) << g.message;
  EXPECT_FALSE(std::filesystem::exists(golden));
  unsetenv("CI");
  g = check_golden(img, golden, dir + "/fail");
  EXPECT_TRUE(g.passed && g.updated) << g.message;
  unsetenv("ERSA_UPDATE_GOLDEN");
  if (ci_before) setenv("CI", ci_saved.c_str(), 1);

  g = check_golden(img, golden, dir + "/fail");
  EXPECT_TRUE(g.passed) << g.message;
  g = check_golden(scene_with_cube_at(0.52), golden, dir + "/fail");
  EXPECT_FALSE(g.passed) << g.message;
}
