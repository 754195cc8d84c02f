#include <gtest/gtest.h>

#include <filesystem>

#include "robot/robot_model.hpp"
#include "test_util.hpp"

namespace ersa::robot {
namespace {

using test::model;

TEST(RobotModel, LinksAndJointsAsPublished) {
  const RobotModel& m = model();
  EXPECT_EQ(m.links().size(), 14u);
  EXPECT_EQ(m.joints().size(), 13u);
  EXPECT_EQ(m.links()[0].name, "lwr_base");  // root first
  const double mass[8] = {1.210, 2.303, 2.303, 2.303, 2.303, 1.601, 1.493, 0.109};
  const char* names[8] = {"lwr_base", "lwr_link1", "lwr_link2", "lwr_link3",
                          "lwr_link4", "lwr_link5", "lwr_link6", "lwr_link7"};
  double arm_mass = 0;
  for (int i = 0; i < 8; ++i) {
    const int l = m.link_index(names[i]);
    ASSERT_GE(l, 0) << names[i];
    ASSERT_TRUE(m.links()[l].inertial);
    EXPECT_DOUBLE_EQ(m.links()[l].inertial->mass, mass[i]) << names[i];
    arm_mass += mass[i];
    // Inertia positive definite and satisfying the triangle inequality.
    const Eigen::Matrix3d& I = m.links()[l].inertial->I_com_link;
    const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();
    EXPECT_GT(ev.minCoeff(), 0.0);
    EXPECT_LE(ev.maxCoeff(), ev.sum() - ev.maxCoeff() + 1e-12);
  }
  EXPECT_NEAR(arm_mass, 13.6, 0.05);
  EXPECT_NEAR(m.tool_mass(), 0.925 + 0.09, 1e-9);  // gripper incl. fingers + camera and bracket

  const double z[7] = {0.11, 0.2005, 0.20, 0.20, 0.20, 0.19, 0.078};
  const Eigen::Vector3d axis[7] = {{0, 0, 1}, {0, -1, 0}, {0, 0, 1}, {0, 1, 0}, {0, 0, 1}, {0, -1, 0}, {0, 0, 1}};
  const double lim[7] = {170, 120, 170, 120, 170, 120, 170};
  const double vel[7] = {110, 110, 128, 128, 204, 184, 184};
  const double eff[7] = {176, 176, 100, 100, 100, 38, 38};
  for (int k = 0; k < 7; ++k) {
    const Joint& j = m.joints()[m.arm_joints()[k]];
    EXPECT_EQ(j.name, "lwr_a" + std::to_string(k + 1));
    EXPECT_TRUE(j.X_parent_joint.translation().isApprox(Eigen::Vector3d(0, 0, z[k]), 1e-12)) << j.name;
    EXPECT_TRUE(j.X_parent_joint.linear().isIdentity(1e-12));
    EXPECT_TRUE(j.axis.isApprox(axis[k], 1e-12)) << j.name;
    EXPECT_NEAR(m.q_upper()[k], lim[k] * M_PI / 180, 1e-9);
    EXPECT_NEAR(m.q_lower()[k], -lim[k] * M_PI / 180, 1e-9);
    EXPECT_NEAR(m.velocity_limits()[k], vel[k] * M_PI / 180, 1e-9);
    EXPECT_DOUBLE_EQ(m.effort_limits()[k], eff[k]);
  }
}

TEST(RobotModel, GripperFingersAndFrames) {
  const RobotModel& m = model();
  ASSERT_EQ(m.finger_joints().size(), 2u);
  const Joint& left = m.joints()[m.finger_joints()[0]];
  const Joint& right = m.joints()[m.finger_joints()[1]];
  EXPECT_EQ(left.type, JointType::prismatic);
  EXPECT_DOUBLE_EQ(left.lower, 0.0);
  EXPECT_DOUBLE_EQ(left.upper, 0.0425);
  EXPECT_DOUBLE_EQ(right.upper, 0.0425);
  ASSERT_TRUE(right.mimic);
  EXPECT_EQ(right.mimic->joint, m.finger_joints()[0]);
  EXPECT_DOUBLE_EQ(right.mimic->multiplier, 1.0);
  EXPECT_FALSE(left.mimic);
  // Opening directions in gripper_base axes are opposite: left +y, right -y.
  EXPECT_TRUE((left.X_parent_joint.linear() * left.axis).isApprox(Eigen::Vector3d::UnitY(), 1e-9));
  EXPECT_TRUE((right.X_parent_joint.linear() * right.axis).isApprox(-Eigen::Vector3d::UnitY(), 1e-9));
  // Pads: boxes 22 x 37.5 mm contact area, centres 0.13 m along the approach axis.
  for (int j : m.finger_joints()) {
    const Link& finger = m.links()[m.joints()[j].child_link];
    const CollisionShape* pad = nullptr;
    for (const auto& c : finger.collisions)
      if (c.name == "pad") pad = &c;
    ASSERT_NE(pad, nullptr) << finger.name;
    EXPECT_EQ(pad->geometry.type, Geometry::Type::box);
    EXPECT_NEAR(pad->geometry.box_size.x(), 0.022, 1e-12);
    EXPECT_NEAR(pad->geometry.box_size.z(), 0.0375, 1e-12);
    EXPECT_NEAR(m.joints()[j].X_parent_joint.translation().z(), 0.13, 1e-12);
  }
  // TCP 0.13 m out along the flange z, same axes.
  EXPECT_TRUE(m.X_flange_tcp().translation().isApprox(Eigen::Vector3d(0, 0, 0.13), 1e-12));
  EXPECT_TRUE(m.X_flange_tcp().linear().isIdentity(1e-12));
  // Camera optical frame: looks along the approach axis, image y (down) towards the gripper axis.
  const Eigen::Matrix3d R = m.X_flange_camera().linear();
  EXPECT_TRUE(R.col(2).isApprox(Eigen::Vector3d::UnitZ(), 1e-9));
  EXPECT_TRUE(R.col(0).isApprox(Eigen::Vector3d::UnitY(), 1e-9));
  EXPECT_TRUE(R.col(1).isApprox(-Eigen::Vector3d::UnitX(), 1e-9));
  EXPECT_TRUE(m.X_flange_camera().translation().isApprox(Eigen::Vector3d(0.06, 0, 0.08), 1e-9));
}

TEST(RobotModel, FingersOutOfTheCameraView) {
  // Every corner of the finger boxes (open and closed) lies outside the D435 depth FOV
  // (87 x 58 deg; the narrow one is along the image y, i.e. the camera's offset direction).
  const RobotModel& m = model();
  const Eigen::Isometry3d X_camera_flange = m.X_flange_camera().inverse();
  const int gripper = m.link_index("gripper_base");
  for (double q : {0.0, 0.0425}) {
    for (int j : m.finger_joints()) {
      const Joint& jt = m.joints()[j];
      ASSERT_EQ(jt.parent_link, gripper);
      const Eigen::Isometry3d X_flange_finger = joint_transform(jt, q);  // gripper_base = flange
      for (const auto& c : m.links()[jt.child_link].collisions) {
        for (int corner = 0; corner < 8; ++corner) {
          const Eigen::Vector3d s((corner & 1) ? 0.5 : -0.5, (corner & 2) ? 0.5 : -0.5, (corner & 4) ? 0.5 : -0.5);
          const Eigen::Vector3d p = X_camera_flange * X_flange_finger * c.X_link_geometry *
                                    Eigen::Vector3d(s.cwiseProduct(c.geometry.box_size));
          const double vertical = std::atan2(std::abs(p.y()), p.z()) * 180 / M_PI;
          EXPECT_GT(vertical, 29.0) << c.name << " corner " << corner;
        }
      }
    }
  }
}

TEST(RobotModel, MeshPathsAreAbsoluteAndExist) {
  int meshes = 0;
  for (const Link& l : model().links()) {
    for (const VisualShape& v : l.visuals) {
      ASSERT_EQ(v.geometry.type, Geometry::Type::mesh);
      EXPECT_TRUE(std::filesystem::path(v.geometry.mesh_path).is_absolute());
      EXPECT_TRUE(std::filesystem::exists(v.geometry.mesh_path)) << v.geometry.mesh_path;
      EXPECT_FALSE(v.material.empty());
      ++meshes;
    }
    for (const CollisionShape& c : l.collisions) EXPECT_NE(c.geometry.type, Geometry::Type::mesh) << l.name;
  }
  EXPECT_GE(meshes, 14);
  const Link& link1 = model().links()[model().link_index("lwr_link1")];
  EXPECT_TRUE(link1.visuals[0].rgba.isApprox(Eigen::Vector4d(1.0, 0.5, 0.05, 1.0), 1e-6));  // urdfdom stores floats
}

void expect_load_error(const std::string& path, const std::string& fragment, const RobotModelConfig& config = {}) {
  try {
    RobotModel::load(path, config);
    FAIL() << "no error for " << path;
  } catch (const RobotModelError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(fragment), std::string::npos) << what;
  }
}

TEST(RobotModel, LoadErrorsNameTheFile) {
  expect_load_error("/nonexistent/dir/robot.urdf", "cannot open");
  expect_load_error(std::string(ERSA_ROBOT_TEST_DATA) + "/broken.urdf", "not a valid URDF");
  expect_load_error(std::string(ERSA_ROBOT_TEST_DATA) + "/not_xml.urdf", "not a valid URDF");
  RobotModelConfig config;
  config.tcp_link = "no_such_tcp";
  expect_load_error(default_robot_urdf_path(), "no link 'no_such_tcp'", config);
  config = {};
  config.arm_joints[6] = "finger_left_joint";
  expect_load_error(default_robot_urdf_path(), "not revolute", config);
}

}  // namespace
}  // namespace ersa::robot
