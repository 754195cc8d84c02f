#include "render/frame_io.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>

using namespace ersa::render;

TEST(FrameIo, DepthMillimetreConversion) {
  cv::Mat m(1, 5, CV_32FC1);
  m.at<float>(0, 0) = 0.0f;
  m.at<float>(0, 1) = 0.5004f;
  m.at<float>(0, 2) = 0.5006f;
  m.at<float>(0, 3) = 70.0f;  // beyond 16 bits of mm
  m.at<float>(0, 4) = 0.11f;
  const cv::Mat mm = depth_to_mm(m);
  EXPECT_EQ(mm.at<std::uint16_t>(0, 0), 0);
  EXPECT_EQ(mm.at<std::uint16_t>(0, 1), 500);
  EXPECT_EQ(mm.at<std::uint16_t>(0, 2), 501);
  EXPECT_EQ(mm.at<std::uint16_t>(0, 3), 0);
  EXPECT_EQ(mm.at<std::uint16_t>(0, 4), 110);
  EXPECT_NEAR(depth_from_mm(mm).at<float>(0, 1), 0.5f, 1e-7);
}

TEST(FrameIo, CameraJsonRoundTrip) {
  const CameraIntrinsics K = d435_depth_1280x720();
  Eigen::Isometry3d X = look_at({0.5, 0.05, 0.5}, {0.5, 0.05, 0.0}, Eigen::Vector3d::UnitX());
  X.translation() = Eigen::Vector3d(0.1, 0.2, 0.3);
  const nlohmann::json j = camera_json(K, X, "depth");
  EXPECT_EQ(j.at("depth_unit_m").get<double>(), 0.001);
  CameraIntrinsics K2;
  Eigen::Isometry3d X2;
  parse_camera_json(nlohmann::json::parse(j.dump()), K2, X2);
  EXPECT_EQ(K2.width, 1280);
  EXPECT_DOUBLE_EQ(K2.fx, K.fx);
  EXPECT_DOUBLE_EQ(K2.cy, K.cy);
  EXPECT_TRUE(X2.isApprox(X, 1e-12));
  nlohmann::json bad = j;
  bad.erase("fx");
  try {
    parse_camera_json(bad, K2, X2);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("fx"), std::string::npos);
  }
}

TEST(FrameIo, SidecarPath) {
  EXPECT_EQ(sidecar_path("/tmp/a/frame_0001.png"), "/tmp/a/frame_0001.json");
  EXPECT_THROW(write_png("/proc/definitely/not/here.png", cv::Mat(2, 2, CV_8UC3)), std::exception);
}
