// Back-face culling of closed meshes (RendererConfig::cull_closed_back_faces): the closed
// primitives are wound counter-clockwise seen from outside (else culling would drop front faces),
// and culling changes only isolated silhouette pixels of a many-object scene.
#include "render/renderer.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

using namespace ersa::render;

namespace {

Eigen::Isometry3d at(double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

// Every triangle's geometric normal (right-hand rule over its winding) points the way its vertex
// normals do, and away from the centre of the unit primitive.
void expect_outward_ccw(const MeshData& m, const char* name) {
  ASSERT_TRUE(m.closed) << name;
  for (std::size_t t = 0; t < m.triangle_count(); ++t) {
    const auto& a = m.positions[m.indices[3 * t]];
    const auto& b = m.positions[m.indices[3 * t + 1]];
    const auto& c = m.positions[m.indices[3 * t + 2]];
    const Eigen::Vector3f g = (b - a).cross(c - a);
    if (g.norm() < 1e-9f) continue;  // degenerate sliver at a sphere's pole
    const Eigen::Vector3f n = m.normals[m.indices[3 * t]] + m.normals[m.indices[3 * t + 1]] + m.normals[m.indices[3 * t + 2]];
    EXPECT_GT(g.dot(n), 0.0f) << name << " triangle " << t;
    EXPECT_GT(g.dot((a + b + c) / 3.0f), 0.0f) << name << " triangle " << t;
  }
}

}  // namespace

TEST(BackFaceCulling, ClosedPrimitivesAreWoundOutward) {
  expect_outward_ccw(*unit_box(), "box");
  expect_outward_ccw(*unit_cylinder(), "cylinder");
  expect_outward_ccw(*unit_sphere(), "sphere");
  EXPECT_FALSE(unit_plane()->closed);  // one-sided quad: never culled
}

TEST(BackFaceCulling, ChangesOnlyIsolatedSilhouettePixels) {
  RendererConfig on;
  on.cull_closed_back_faces = true;
  static Renderer culled(on);
  static Renderer reference;  // default: no culling
  RenderScene s;
  s.add(Primitive::Box, {0.85f, 0.8f, 0.7f, 1.0f}, at(0.5, 0.0, -0.02), {1.2, 1.0, 0.04});
  const MeshId sphere = s.add_mesh(unit_sphere(32, 16));
  for (int i = 0; i < 20; ++i)
    s.add(sphere, {0.2f + 0.03f * i, 0.3f, 0.8f, 1.0f}, at(0.3 + 0.1 * (i % 5), -0.2 + 0.1 * (i / 5), 0.03), {0.06, 0.06, 0.06});
  for (int i = 0; i < 6; ++i)
    s.add(Primitive::Cylinder, {0.8f, 0.1f, 0.1f, i % 2 ? 0.6f : 1.0f}, at(0.35 + 0.05 * i, 0.3, 0.03), {0.04, 0.04, 0.06});
  // A mirrored box (negative scale turns the winding round) must still be drawn.
  s.add(Primitive::Box, {0.1f, 0.7f, 0.2f, 1.0f}, at(0.75, 0.3, 0.02), {-0.04, 0.04, 0.04});
  for (const Eigen::Vector3d eye : {Eigen::Vector3d(0.9, 0.4, 0.6), Eigen::Vector3d(0.52, 0.03, 0.5), Eigen::Vector3d(1.8, 1.2, 0.3)}) {
    const Eigen::Isometry3d X = look_at(eye, {0.5, 0.0, 0.0});
    const CameraIntrinsics K = intrinsics_from_hfov(1024, 768, 1.0);
    const cv::Mat a = culled.render_colour(s, K, X), b = reference.render_colour(s, K, X);
    cv::Mat diff;
    cv::absdiff(a, b, diff);
    cv::Mat any;
    cv::transform(diff, any, cv::Matx13f(1, 1, 1));
    any = any > 0;
    const int n = cv::countNonZero(any);
    EXPECT_LE(n, 40) << "colour pixels changed from " << eye.transpose() << " in " << cv::boundingRect(any);  // of 786k; 6-15 seen
    const cv::Mat da = culled.render_depth(s, d435_depth_640x480(), X), db = reference.render_depth(s, d435_depth_640x480(), X);
    cv::Mat dd = da != db;
    EXPECT_LE(cv::countNonZero(dd), 10) << "depth pixels changed from " << eye.transpose();
    EXPECT_LE(cv::norm(da, db, cv::NORM_INF), 1e-3);  // where they differ, by a sliver
  }
}
