// Rendering oracles: pixels where the pinhole model says, depth equal to closed-form geometry,
// reproducible bits, and a golden image of a small fixed scene.
#include "render/depth_model.hpp"
#include "render/frame_io.hpp"
#include "render/image_compare.hpp"
#include "test_util.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <random>

using namespace ersa::render;
using ersa::render::test::renderer;
using ersa::render::test::translation;

namespace {

cv::Vec3b background_bgr() {
  const auto& bg = renderer().config().background_rgb;
  auto q = [](float v) { return static_cast<unsigned char>(std::lround(v * 255.0f)); };
  return {q(bg.z()), q(bg.y()), q(bg.x())};
}

// The small study-like scene used by several tests and the golden image.
RenderScene table_scene() {
  RenderScene s;
  s.add(Primitive::Box, {0.85f, 0.80f, 0.70f, 1.0f}, translation(0.5, 0.0, -0.02), {1.2, 1.0, 0.04});
  s.add(Primitive::Box, {0.1f, 0.25f, 0.9f, 1.0f}, translation(0.50, 0.05, 0.02), {0.04, 0.04, 0.04});
  Eigen::Isometry3d X_cyl = translation(0.45, -0.05, 0.03);
  s.add(Primitive::Cylinder, {0.85f, 0.1f, 0.1f, 1.0f}, X_cyl, {0.04, 0.04, 0.06});
  s.add(Primitive::Box, {0.1f, 0.7f, 0.2f, 1.0f}, translation(0.35, 0.40, 0.05), {0.16, 0.16, 0.10});
  add_rectangle_outline(s, translation(0.50, 0.05, 0.0), 0.16, 0.12);
  for (double y : {-0.30, -0.40, -0.50, -0.60}) add_cross(s, translation(0.30, y, 0.0));
  s.add(Primitive::Sphere, {0.9f, 0.8f, 0.1f, 1.0f}, translation(0.6, -0.3, 0.05), {0.1, 0.1, 0.1});
  return s;
}

Eigen::Isometry3d overview_camera() { return look_at({1.1, 0.25, 0.7}, {0.45, -0.1, 0.0}); }

}  // namespace

TEST(Render, ContextIsLlvmpipeWithFixedThreads) {
  renderer();
  EXPECT_NE(renderer().context().renderer_string().find("llvmpipe"), std::string::npos)
      << renderer().context().renderer_string();
  const char* t = std::getenv("LP_NUM_THREADS");
  ASSERT_NE(t, nullptr);
}

// A fronto-parallel square projects affinely, so its pixel centroid is the projection of its
// centre: compare with the pinhole formula at random poses, for both D435 colour and depth.
TEST(Render, ProjectionOracleSquareCentroidWithinHalfPixel) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (const auto& K : {d435_colour_640x480(), d435_depth_640x480(), d435_colour_1280x720()}) {
    for (int i = 0; i < 12; ++i) {
      const Eigen::Isometry3d X_world_camera = look_at({0.5 + 0.2 * U(rng), 0.2 * U(rng), 0.6 + 0.2 * U(rng)},
                                                       {0.5 + 0.1 * U(rng), 0.1 * U(rng), 0.0});
      const double z = 0.3 + 0.3 * std::abs(U(rng));
      const Eigen::Vector3d p_camera(0.12 * U(rng) * z, 0.09 * U(rng) * z, z);
      // The square's frame: the camera's orientation at p, normal -optical z (facing the camera).
      Eigen::Isometry3d X_world_square = X_world_camera;
      X_world_square.translation() = X_world_camera * p_camera;
      RenderScene s;
      s.add(Primitive::Plane, {0.9f, 0.1f, 0.1f, 1.0f}, X_world_square, {0.02, 0.02, 1.0});
      const cv::Mat img = renderer().render_colour(s, K, X_world_camera);
      double u = 0, v = 0;
      int n = 0;
      ASSERT_TRUE(test::foreground_centroid(img, background_bgr(), u, v, n));
      const auto uv = project(K, p_camera);
      ASSERT_TRUE(uv);
      const double side_px = 0.02 * K.fx / z;
      EXPECT_NEAR(n, side_px * side_px, 4.0 * side_px + 4.0);  // area: edge pixels at most
      EXPECT_NEAR(u, uv->x(), 0.5) << "pose " << i;
      EXPECT_NEAR(v, uv->y(), 0.5) << "pose " << i;
    }
  }
}

// A small sphere on the optical axis of a tilted camera: its outline is symmetric about the
// principal point, so the centroid is exactly (cx, cy).
TEST(Render, ProjectionOracleSphereOnAxis) {
  const CameraIntrinsics K = d435_colour_640x480();
  const Eigen::Isometry3d X_world_camera = look_at({0.8, 0.3, 0.5}, {0.5, 0.0, 0.0});
  RenderScene s;
  s.add(Primitive::Sphere, {0.1f, 0.1f, 0.9f, 1.0f}, translation(0.5, 0.0, 0.0), {0.03, 0.03, 0.03});
  const cv::Mat img = renderer().render_colour(s, K, X_world_camera);
  double u = 0, v = 0;
  int n = 0;
  ASSERT_TRUE(test::foreground_centroid(img, background_bgr(), u, v, n));
  EXPECT_NEAR(u, K.cx, 0.5);
  EXPECT_NEAR(v, K.cy, 0.5);
}

TEST(Render, DepthOfPlaneAtCentreWithinOneMillimetre) {
  for (const auto& K : {d435_depth_640x480(), d435_depth_1280x720()}) {
    for (double d : {0.15, 0.5, 1.0, 3.0}) {
      const Eigen::Isometry3d X_world_camera = look_at({0.5, 0.0, d}, {0.5, 0.0, 0.0}, Eigen::Vector3d::UnitX());
      RenderScene s;
      s.add(Primitive::Plane, {1, 1, 1, 1}, translation(0.5, 0.0, 0.0), {10.0, 10.0, 1.0});
      const cv::Mat depth = renderer().render_depth(s, K, X_world_camera);
      const float centre = depth.at<float>(static_cast<int>(std::lround(K.cy)), static_cast<int>(std::lround(K.cx)));
      EXPECT_NEAR(centre, d, 0.001) << "distance " << d;
      // Depth is along optical z, not the ray: a fronto-parallel plane is flat everywhere.
      EXPECT_NEAR(depth.at<float>(5, 5), d, 0.001);
    }
  }
}

// Tilted plane: every pixel's depth equals the ray-plane intersection's optical z.
TEST(Render, DepthOfTiltedPlaneMatchesRayIntersection) {
  const CameraIntrinsics K = d435_depth_640x480();
  const Eigen::Isometry3d X_world_camera = look_at({0.9, 0.2, 0.6}, {0.5, 0.0, 0.0});
  RenderScene s;
  s.add(Primitive::Plane, {1, 1, 1, 1}, translation(0.5, 0.0, 0.0), {20.0, 20.0, 1.0});
  const cv::Mat depth = renderer().render_depth(s, K, X_world_camera);
  const Eigen::Isometry3d X_camera_world = X_world_camera.inverse();
  const Eigen::Vector3d n_camera = X_camera_world.linear() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d p0_camera = X_camera_world * Eigen::Vector3d(0.5, 0.0, 0.0);
  double max_err = 0;
  for (int v = 0; v < K.height; v += 7)
    for (int u = 0; u < K.width; u += 7) {
      const Eigen::Vector3d ray = back_project(K, u, v, 1.0);  // optical z = 1 along the ray
      const double denom = n_camera.dot(ray);
      if (std::abs(denom) < 1e-6) continue;
      const double z = n_camera.dot(p0_camera) / denom;
      if (z <= 0 || z > 5.0) continue;
      max_err = std::max(max_err, std::abs(static_cast<double>(depth.at<float>(v, u)) - z));
    }
  EXPECT_LT(max_err, 0.001);
}

TEST(Render, EmptySceneIsBackgroundAndInvalidDepth) {
  RenderScene s;
  const cv::Mat img = renderer().render_colour(s, d435_colour_640x480(), overview_camera());
  const cv::Mat depth = renderer().render_depth(s, d435_depth_640x480(), overview_camera());
  EXPECT_EQ(cv::countNonZero(depth), 0);
  const cv::Vec3b bg = background_bgr();
  EXPECT_EQ(img.at<cv::Vec3b>(100, 100), bg);
}

TEST(Render, TwoRendersAreBitIdentical) {
  const RenderScene s = table_scene();
  const cv::Mat a = renderer().render_colour(s, d435_colour_640x480(), overview_camera());
  const cv::Mat da = renderer().render_depth(s, d435_depth_640x480(), overview_camera());
  // A different size in between must not leave state behind.
  (void)renderer().render_colour(s, d435_colour_1280x720(), overview_camera());
  const cv::Mat b = renderer().render_colour(s, d435_colour_640x480(), overview_camera());
  const cv::Mat db = renderer().render_depth(s, d435_depth_640x480(), overview_camera());
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(da, db, cv::NORM_INF), 0.0);
  // A second renderer (second context) gives the same bits.
  Renderer other;
  const cv::Mat c = other.render_colour(s, d435_colour_640x480(), overview_camera());
  EXPECT_EQ(cv::norm(a, c, cv::NORM_INF), 0.0);
}

TEST(Render, MeshesAreUploadedOnce) {
  Renderer r;
  RenderScene s = table_scene();
  (void)r.render_colour(s, d435_colour_640x480(), overview_camera());
  const std::size_t n = r.uploaded_mesh_count();
  EXPECT_GE(n, 3u);  // box, cylinder, sphere at least; planes unused here
  for (int i = 0; i < 3; ++i) {
    s.drawables[1].X_world_drawable.translation().x() += 0.01;
    (void)r.render_colour(s, d435_colour_640x480(), overview_camera());
    (void)r.render_depth(s, d435_depth_640x480(), overview_camera());
  }
  RenderScene s2 = table_scene();  // a new scene shares the cached unit primitives
  (void)r.render_colour(s2, d435_colour_640x480(), overview_camera());
  EXPECT_EQ(r.uploaded_mesh_count(), n);
}

TEST(Render, ColoursAreTheDrawablesColoursUnderTheKeyLight) {
  // Seen from straight above, a top face gets ambient + key * cos(angle to the light).
  RenderScene s;
  s.add(Primitive::Box, {0.8f, 0.2f, 0.1f, 1.0f}, translation(0.5, 0.0, 0.0), {0.2, 0.2, 0.02});
  const CameraIntrinsics K = d435_colour_640x480();
  const cv::Mat img = renderer().render_colour(s, K, look_at({0.5, 0.0, 0.5}, {0.5, 0.0, 0.0}, Eigen::Vector3d::UnitX()));
  const auto& cfg = renderer().config();
  const double cosang = -cfg.key_light_direction_world.normalized().z();
  const double f = std::min(1.0, cfg.ambient + cfg.key_intensity * cosang);
  const cv::Vec3b p = img.at<cv::Vec3b>(240, 320);
  EXPECT_NEAR(p[2], 255.0 * std::min(1.0, 0.8 * f), 2.0);
  EXPECT_NEAR(p[1], 255.0 * 0.2 * f, 2.0);
  EXPECT_NEAR(p[0], 255.0 * 0.1 * f, 2.0);
}

TEST(Render, WritesFramesWithSidecars) {
  const RenderScene s = table_scene();
  const std::string dir = test::output_dir("frames");
  const CameraIntrinsics Kc = d435_colour_640x480(), Kd = d435_depth_640x480();
  const cv::Mat colour = renderer().render_colour(s, Kc, overview_camera());
  const cv::Mat depth = apply_d435_depth_model(renderer().render_depth(s, Kd, overview_camera()), Kd.fx, 1);
  write_colour_frame(dir + "/overview_colour.png", colour, Kc, overview_camera());
  write_depth_frame(dir + "/overview_depth.png", depth, Kd, overview_camera());
  write_png(dir + "/overview_depth_preview.png", depth_preview(depth, 0.4, 1.6));
  const cv::Mat back = cv::imread(dir + "/overview_depth.png", cv::IMREAD_UNCHANGED);
  ASSERT_EQ(back.type(), CV_16UC1);
  EXPECT_EQ(cv::norm(back, depth_to_mm(depth), cv::NORM_INF), 0.0);
  const cv::Mat cback = cv::imread(dir + "/overview_colour.png", cv::IMREAD_COLOR);
  EXPECT_EQ(cv::norm(cback, colour, cv::NORM_INF), 0.0);
}

// Golden image of the fixed scene above. Refresh on purpose: ERSA_UPDATE_GOLDEN=1 (docs/rendering.md).
TEST(Render, GoldenTableScene) {
  const cv::Mat img = renderer().render_colour(table_scene(), d435_colour_640x480(), overview_camera());
  const GoldenResult g = check_golden(img, std::string(ERSA_RENDER_GOLDEN_DIR) + "/table_scene.png",
                                      test::output_dir("golden-failures"));
  EXPECT_TRUE(g.passed) << g.message;
}
