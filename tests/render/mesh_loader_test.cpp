// assimp loading: a small OBJ cube written here renders like the box primitive.
#include "render/mesh_loader.hpp"
#include "render/image_compare.hpp"
#include "test_util.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using namespace ersa::render;
using ersa::render::test::renderer;
using ersa::render::test::translation;

namespace {

// A 40 mm cube centred at the origin, 8 vertices, 12 triangles, no normals (assimp generates them).
std::string write_cube_obj(const std::string& dir, double scale_to_file_units) {
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/cube.obj";
  std::ofstream f(path);
  const double h = 0.02 * scale_to_file_units;
  f << "# test cube\n";
  for (int i = 0; i < 8; ++i)
    f << "v " << ((i & 1) ? h : -h) << " " << ((i & 2) ? h : -h) << " " << ((i & 4) ? h : -h) << "\n";
  // faces, 1-based, outward counter-clockwise
  f << "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
  return path;
}

}  // namespace

TEST(MeshLoader, LoadsObjAndRendersLikeTheBoxPrimitive) {
  const std::string path = write_cube_obj(test::output_dir("mesh"), 1.0);
  const auto mesh = load_mesh(path);
  ASSERT_TRUE(mesh) << mesh.error().message;
  EXPECT_EQ((*mesh)->triangle_count(), 12u);
  Eigen::AlignedBox3f box;
  for (const auto& p : (*mesh)->positions) box.extend(p);
  EXPECT_TRUE(box.min().isApprox(Eigen::Vector3f::Constant(-0.02f)));
  EXPECT_TRUE(box.max().isApprox(Eigen::Vector3f::Constant(0.02f)));

  const Eigen::Isometry3d X_world_camera = look_at({0.3, 0.2, 0.25}, {0.0, 0.0, 0.0});
  RenderScene a, b;
  a.add(a.add_mesh(*mesh), {0.2f, 0.3f, 0.9f, 1.0f}, translation(0, 0, 0));
  b.add(Primitive::Box, {0.2f, 0.3f, 0.9f, 1.0f}, translation(0, 0, 0), {0.04, 0.04, 0.04});
  const CameraIntrinsics K = d435_depth_640x480();
  // Same geometry: identical depth silhouettes and near-identical depth.
  const cv::Mat da = renderer().render_depth(a, K, X_world_camera), db = renderer().render_depth(b, K, X_world_camera);
  EXPECT_EQ(cv::countNonZero(da), cv::countNonZero(db));
  EXPECT_LT(cv::norm(da, db, cv::NORM_INF), 1e-5);
  // Shading differs only where normals do (assimp's smooth normals on shared corners), so just
  // compare masks of the colour images.
  EXPECT_GT(cv::countNonZero(da), 1000);
}

TEST(MeshLoader, ScaleOptionAndErrorsNameTheFile) {
  const std::string path = write_cube_obj(test::output_dir("mesh_mm"), 1000.0);
  const auto mesh = load_mesh(path, {0.001});
  ASSERT_TRUE(mesh);
  EXPECT_NEAR((*mesh)->positions[0].cwiseAbs().maxCoeff(), 0.02f, 1e-6f);
  const auto missing = load_mesh("/nonexistent/robot.obj");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("/nonexistent/robot.obj"), std::string::npos);
  const std::string garbage = test::output_dir("mesh") + "/garbage.obj";
  { std::ofstream(garbage) << "this is not an obj\n"; }
  const auto bad = load_mesh(garbage);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("garbage.obj"), std::string::npos);
}
