// The cell's render scene and cameras: contents, pose updates without reallocation, link poses
// against Bullet and KDL, camera views against closed-form projections, scenario overrides,
// the wrist depth model.
#include "cell/cameras.hpp"
#include "cell/world_scene.hpp"
#include "cell_test_support.hpp"
#include "render/depth_model.hpp"
#include "robot/kinematics.hpp"

#include <algorithm>

using namespace ersa;
using namespace ersa::cell;
using namespace ersa::cell::test;

namespace {

bool in_image(const render::CameraIntrinsics& K, const Eigen::Isometry3d& X_world_camera, const Eigen::Vector3d& p_world,
              double margin_px = 1.0) {
  const auto uv = render::project(K, X_world_camera.inverse() * p_world);
  return uv && uv->x() >= margin_px && uv->y() >= margin_px && uv->x() <= K.width - 1 - margin_px &&
         uv->y() <= K.height - 1 - margin_px;
}

std::size_t visual_count(const robot::RobotModel& m) {
  std::size_t n = 0;
  for (const auto& l : m.links()) n += l.visuals.size();
  return n;
}

}  // namespace

TEST(WorldScene, HoldsCellRobotAndObjects) {
  auto w = make_world();
  const int id = w->spawn_object("dip", at(0.5, 0.05, 0.03));
  WorldScene scene(*w);
  // table 1 + 4 legs + floor 1 + rectangle 4 bars + 4 crosses x 2 bars + container 5 boxes
  EXPECT_EQ(scene.static_drawable_count(), 1u + 4u + 1u + 4u + 8u + 5u);
  EXPECT_EQ(scene.robot_drawable_count(), visual_count(w->robot_model()));
  EXPECT_GE(scene.robot_drawable_count(), 13u);
  ASSERT_EQ(scene.object_drawable_count(), 1u);
  const auto& d = scene.scene().drawables.back();
  EXPECT_TRUE(d.X_world_drawable.isApprox(w->object(id)->X_world_object, 1e-12));
  EXPECT_NEAR(d.scale.x(), 0.04, 1e-12);
  EXPECT_NEAR(d.scale.z(), 0.06, 1e-12);
  EXPECT_NEAR(d.rgba.x(), 0.85f, 1e-6);
  w->remove_object(id);
  scene.update(*w);
  EXPECT_EQ(scene.object_drawable_count(), 0u);
}

TEST(WorldScene, UpdateOnlyRewritesPoses) {
  auto w = make_world();
  // Both classes present from the start: the renderer uploads a mesh when it first draws it.
  w->spawn_object("dip", at(0.3, 0.1, 0.03));
  w->spawn_object("place", at(0.3, 0.2, 0.02));
  WorldScene scene(*w);
  auto& r = *renderer();
  cv::Mat img;
  r.render_colour(scene.scene(), render::intrinsics_from_hfov(160, 120, 1.0), render::look_at({1.5, 0, 1}, {0.3, 0, 0.2}), img);
  const std::size_t meshes = scene.scene().meshes().size(), uploaded = r.uploaded_mesh_count();
  const auto* storage = scene.scene().drawables.data();
  const auto before = scene.scene().drawables[scene.static_drawable_count()].X_world_drawable;
  // Move the arm and add objects within the reserved capacity.
  ASSERT_TRUE(put_tcp(*w, tcp_down(kObservation)));
  for (int k = 0; k < 5; ++k) w->spawn_object(k % 2 ? "place" : "dip", at(0.45 + 0.02 * k, 0.05, 0.03));
  scene.update(*w);
  r.render_colour(scene.scene(), render::intrinsics_from_hfov(160, 120, 1.0), render::look_at({1.5, 0, 1}, {0.3, 0, 0.2}), img);
  EXPECT_EQ(scene.scene().meshes().size(), meshes);
  EXPECT_EQ(r.uploaded_mesh_count(), uploaded);
  EXPECT_EQ(scene.scene().drawables.data(), storage);
  EXPECT_EQ(scene.object_drawable_count(), 7u);
  // The base does not move; a distal link does.
  EXPECT_TRUE(scene.scene().drawables[scene.static_drawable_count()].X_world_drawable.isApprox(before, 1e-12));
  const auto& model = w->robot_model();
  EXPECT_GT((scene.X_world_links()[model.flange_link()].translation() - before.translation()).norm(), 0.3);
  // A second scene shares the process-wide meshes: nothing new to upload.
  WorldScene scene2(*w);
  r.render_colour(scene2.scene(), render::intrinsics_from_hfov(160, 120, 1.0), render::look_at({1.5, 0, 1}, {0.3, 0, 0.2}), img);
  EXPECT_EQ(r.uploaded_mesh_count(), uploaded);
}

TEST(WorldScene, LinkPosesAgreeWithBulletAndKdl) {
  auto w = make_world();
  ASSERT_TRUE(put_tcp(*w, tcp_down(kObservation)));
  WorldScene scene(*w);
  const auto& model = w->robot_model();
  for (const std::string name : {"lwr_link2", "lwr_link4", "lwr_link7", "gripper_base"}) {
    const auto X_bullet = w->X_world_link_bullet(name);
    const auto& X_scene = scene.X_world_links()[model.link_index(name)];
    EXPECT_LT((X_bullet.translation() - X_scene.translation()).norm(), 1e-6) << name;
    EXPECT_LT(Eigen::AngleAxisd(X_bullet.linear().transpose() * X_scene.linear()).angle(), 1e-6) << name;
  }
  robot::RobotData data(model);
  const auto X_kdl = w->X_world_base() * robot::X_base_camera(model, data, w->q());
  const auto cams = cell_cameras(w->cell(), model);
  const auto X_cam = camera_pose(*find_camera(cams, "wrist"), scene);
  EXPECT_TRUE(X_cam.isApprox(X_kdl, 1e-9));
  // robot-model.md: optical z along the approach axis, 5 cm behind the TCP and 6 cm beside it.
  const auto X_tcp = w->X_world_tcp();
  EXPECT_GT(X_cam.linear().col(2).dot(X_tcp.linear().col(2)), 1 - 1e-9);
  const Eigen::Vector3d p_tcp_cam = X_tcp.inverse() * X_cam.translation();
  EXPECT_NEAR(p_tcp_cam.x(), 0.06, 1e-9);
  EXPECT_NEAR(p_tcp_cam.z(), -0.05, 1e-9);
}

TEST(Cameras, DefaultsAndIntrinsics) {
  auto w = make_world();
  const auto cams = cell_cameras(w->cell(), w->robot_model());
  EXPECT_EQ(camera_names(cams), "wrist, study, top");
  const auto* wrist = find_camera(cams, "wrist");
  ASSERT_NE(wrist, nullptr);
  EXPECT_EQ(wrist->K.width, 640);
  EXPECT_DOUBLE_EQ(wrist->K.fx, 613.8);
  EXPECT_DOUBLE_EQ(wrist->K_depth.fx, 382.6);
  EXPECT_TRUE(wrist->d435_depth);
  EXPECT_EQ(wrist->link, w->robot_model().camera_link());
  EXPECT_EQ(find_camera(cams, "nope"), nullptr);
}

TEST(Cameras, ViewsCoverWhatTheyShould) {
  auto w = make_world();
  const auto& s = w->cell();
  WorldScene scene(*w);
  const auto cams = cell_cameras(s, w->robot_model());
  // Study camera: robot base and shoulder, rectangle, container, every cross.
  {
    const auto* c = find_camera(cams, "study");
    const auto X = camera_pose(*c, scene);
    std::vector<Eigen::Vector3d> pts{{0, 0, 0}, {0, 0, 0.31}, scene.X_world_links()[w->robot_model().tcp_link()].translation()};
    const auto& r = s.fixture("rectangle");
    for (double sx : {-0.5, 0.5})
      for (double sy : {-0.5, 0.5}) pts.push_back(Eigen::Vector3d(r.center[0] + sx * r.size[0], r.center[1] + sy * r.size[1], 0));
    const auto& k = s.fixture("container");
    for (double sx : {-0.5, 0.5})
      for (double sy : {-0.5, 0.5})
        pts.push_back(Eigen::Vector3d(k.center[0] + sx * k.size[0], k.center[1] + sy * k.size[1], k.rim_height));
    for (const auto& p : s.fixture("crosses").positions) pts.push_back(Eigen::Vector3d(p[0], p[1], 0));
    for (const auto& p : pts) EXPECT_TRUE(in_image(c->K, X, p, 20)) << "study camera misses " << p.transpose();
    // From the operator's side (+x), above the table, looking down towards the robot.
    EXPECT_GT(X.translation().x(), 1.0);
    EXPECT_GT(X.translation().z(), 0.6);
    EXPECT_LT(X.linear().col(2).x(), -0.5);
    EXPECT_LT(X.linear().col(2).z(), -0.2);
  }
  // Top camera: straight down; all four table corners in view; operator's right (+y) on the right.
  {
    const auto* c = find_camera(cams, "top");
    const auto X = camera_pose(*c, scene);
    EXPECT_NEAR(X.linear().col(2).z(), -1.0, 1e-12);
    const auto& t = s.table;
    for (double sx : {-0.5, 0.5})
      for (double sy : {-0.5, 0.5})
        EXPECT_TRUE(in_image(c->K, X, {t.center[0] + sx * t.size[0], t.center[1] + sy * t.size[1], 0}));
    const auto right = render::project(c->K, X.inverse() * Eigen::Vector3d(0.3, 0.3, 0));
    const auto left = render::project(c->K, X.inverse() * Eigen::Vector3d(0.3, -0.3, 0));
    EXPECT_GT(right->x(), left->x());
  }
  // Wrist camera at the observation pose: the whole arrival rectangle.
  {
    ASSERT_TRUE(put_tcp(*w, tcp_down(kObservation)));
    scene.update(*w);
    const auto* c = find_camera(cams, "wrist");
    const auto X = camera_pose(*c, scene);
    const auto& r = s.fixture("rectangle");
    for (double sx : {-0.5, 0.5})
      for (double sy : {-0.5, 0.5})
        EXPECT_TRUE(in_image(c->K, X, {r.center[0] + sx * r.size[0], r.center[1] + sy * r.size[1], 0}, 10));
  }
}

TEST(Cameras, ScenarioSectionReplacesAndAdds) {
  task::Scenario s = study_scenario();
  world::CameraConfig study;
  study.name = "study";
  study.width = 320;
  study.height = 240;
  study.fx = study.fy = 300;
  study.cx = 159.5;
  study.cy = 119.5;
  study.pose = world::PoseConfig{{1.2, 0, 0.8}, {0, 0, 0}};
  world::CameraConfig side;
  side.name = "flange";
  side.mount = world::CameraMount{"lwr_link7", {}};
  side.mount->pose.xyz = {0, 0, 0.2};
  world::CameraConfig wrist;
  wrist.name = "wrist";
  wrist.width = 1280;
  wrist.height = 720;
  wrist.fx = 920.7;
  wrist.fy = 920.8;
  wrist.cx = 635.6;
  wrist.cy = 373.1;
  wrist.mount = world::CameraMount{"wrist_camera_optical", {}};
  s.cameras = {study, side, wrist};
  auto w = make_world(s);
  WorldScene scene(*w);
  const auto cams = cell_cameras(s, w->robot_model());
  EXPECT_EQ(camera_names(cams), "wrist, study, top, flange");
  const auto* c = find_camera(cams, "study");
  EXPECT_EQ(c->K.width, 320);
  EXPECT_TRUE(camera_pose(*c, scene).translation().isApprox(Eigen::Vector3d(1.2, 0, 0.8)));
  const auto* f = find_camera(cams, "flange");
  const auto X_f = camera_pose(*f, scene);
  const auto& X7 = scene.X_world_links()[w->robot_model().flange_link()];
  EXPECT_TRUE(X_f.translation().isApprox(X7 * Eigen::Vector3d(0, 0, 0.2), 1e-12));
  const auto* wr = find_camera(cams, "wrist");
  EXPECT_EQ(wr->K.width, 1280);
  EXPECT_DOUBLE_EQ(wr->K_depth.fx, 637.6);  // the measured depth preset for 1280x720
  s.cameras = {side};
  s.cameras[0].mount->link = "no_such_link";
  try {
    cell_cameras(s, w->robot_model());
    FAIL() << "unknown link accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_link"), std::string::npos);
  }
}

TEST(Cameras, WristDepthRangeAndSeededNoise) {
  auto w = make_world();
  ASSERT_TRUE(put_tcp(*w, tcp_down(kObservation)));
  WorldScene scene(*w);
  const auto cams = cell_cameras(w->cell(), w->robot_model());
  const auto& wrist = *find_camera(cams, "wrist");
  CameraFrame a, b, c;
  render_camera(*renderer(), scene, wrist, true, 7, a);
  render_camera(*renderer(), scene, wrist, true, 7, b);
  render_camera(*renderer(), scene, wrist, true, 8, c);
  ASSERT_EQ(a.depth.type(), CV_32FC1);
  EXPECT_EQ(a.depth.cols, 640);
  EXPECT_EQ(cv::norm(a.depth, b.depth, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a.depth, c.depth, cv::NORM_INF), 0.0);
  // The table below the camera: depth = camera height (optical axis vertical), noise as Intel's model.
  const double h = a.X_world_camera.translation().z();
  std::vector<double> err;
  for (int v = 200; v < 280; ++v)
    for (int u = 280; u < 360; ++u) err.push_back(a.depth.at<float>(v, u) - h);
  double mean = 0, ss = 0;
  for (double e : err) mean += e / err.size();
  for (double e : err) ss += (e - mean) * (e - mean);
  const double rms = std::sqrt(ss / err.size());
  EXPECT_LT(std::abs(mean), 0.5e-3);
  const double expected = render::d435_depth_rms(h, wrist.K_depth.fx);
  EXPECT_NEAR(rms, expected, 0.15 * expected);
  // Camera 10 cm above the table (below the 0.11 m minimum range): no valid pixel.
  ASSERT_TRUE(put_tcp(*w, tcp_down({0.5, 0.05, 0.05})));
  scene.update(*w);
  render_camera(*renderer(), scene, wrist, true, 7, a);
  EXPECT_NEAR(a.X_world_camera.translation().z(), 0.10, 1e-9);
  EXPECT_EQ(cv::countNonZero(a.depth), 0);
}
