#include <gtest/gtest.h>

#include "robot/kinematics.hpp"
#include "test_util.hpp"

namespace ersa::robot {
namespace {

using test::model;

TEST(Kinematics, FlangeMatchesStandardDh) {
  RobotData data(model());
  std::mt19937_64 rng(1);
  double worst = 0;
  for (int i = 0; i < 200; ++i) {
    const Vector7d q = test::random_q(rng);
    const Eigen::Isometry3d X = X_base_flange(model(), data, q);
    const Eigen::Isometry3d X_dh = test::dh_flange(q);
    worst = std::max(worst, (X.matrix() - X_dh.matrix()).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-12);
  // Straight up at q = 0: flange at 0.11 + 0.2005 + 0.4 + 0.39 + 0.078 = 1.1785 m.
  const Eigen::Isometry3d X0 = X_base_flange(model(), data, Vector7d::Zero());
  EXPECT_NEAR(X0.translation().z(), 1.1785, 1e-12);
}

TEST(Kinematics, TreeWalkAgreesWithKdlChain) {
  RobotData data(model());
  std::mt19937_64 rng(2);
  const int tcp = model().tcp_link(), cam = model().camera_link(), flange = model().flange_link();
  for (int i = 0; i < 50; ++i) {
    const Vector7d q = test::random_q(rng);
    link_poses(model(), data, q, 0.02);
    EXPECT_TRUE(data.X_base_link[tcp].isApprox(X_base_tcp(model(), data, q), 1e-12));
    EXPECT_TRUE(data.X_base_link[cam].isApprox(X_base_camera(model(), data, q), 1e-12));
    EXPECT_TRUE(data.X_base_link[flange].isApprox(X_base_flange(model(), data, q), 1e-12));
  }
  // Fingers: pad faces 2 q apart along the TCP y axis.
  link_poses(model(), data, Vector7d::Zero(), 0.03);
  const Eigen::Isometry3d X_tcp_left =
      data.X_base_link[tcp].inverse() * data.X_base_link[model().link_index("finger_left")];
  const Eigen::Isometry3d X_tcp_right =
      data.X_base_link[tcp].inverse() * data.X_base_link[model().link_index("finger_right")];
  EXPECT_TRUE(X_tcp_left.translation().isApprox(Eigen::Vector3d(0, 0.03, 0), 1e-12));
  EXPECT_TRUE(X_tcp_right.translation().isApprox(Eigen::Vector3d(0, -0.03, 0), 1e-12));
}

TEST(Kinematics, GripperPointingDownMeansTcpZDown) {
  // A typical pose over the table: arm bent forward, flange z down.
  RobotData data(model());
  Vector7d q;
  q << 0.0, -0.6, 0.0, 1.4, 0.0, -(M_PI - 2.0), 0.0;  // rotation about +y: -q2 + q4 - q6 = pi
  const Eigen::Isometry3d X = X_base_tcp(model(), data, q);
  EXPECT_TRUE(X.linear().col(2).isApprox(-Eigen::Vector3d::UnitZ(), 1e-9)) << X.linear();
  EXPECT_GT(X.translation().x(), 0.3);
}

TEST(Kinematics, JacobianMatchesFiniteDifferences) {
  RobotData data(model());
  std::mt19937_64 rng(3);
  const double h = 1e-6;
  double worst = 0;
  for (int i = 0; i < 30; ++i) {
    const Vector7d q = test::random_q(rng);
    Matrix67d J;
    tcp_jacobian(model(), data, q, J);
    for (int k = 0; k < 7; ++k) {
      Vector7d qp = q, qm = q;
      qp[k] += h;
      qm[k] -= h;
      const Eigen::Isometry3d Xp = X_base_tcp(model(), data, qp), Xm = X_base_tcp(model(), data, qm);
      const Eigen::Vector3d v = (Xp.translation() - Xm.translation()) / (2 * h);
      const Eigen::AngleAxisd aa(Xp.linear() * Xm.linear().transpose());
      const Eigen::Vector3d w = aa.angle() * aa.axis() / (2 * h);
      worst = std::max(worst, (J.col(k).head<3>() - v).norm());
      worst = std::max(worst, (J.col(k).tail<3>() - w).norm());
    }
  }
  EXPECT_LT(worst, 1e-8);
}

}  // namespace
}  // namespace ersa::robot
