#include <gtest/gtest.h>

#include "robot/inverse_kinematics.hpp"
#include "test_util.hpp"

namespace ersa::robot {
namespace {

using test::model;

Vector7d home() {
  Vector7d q;
  q << 0.0, -0.6, 0.0, 1.4, 0.0, -(M_PI - 2.0), 0.0;
  return q;
}

TEST(InverseKinematics, ReachesRandomReachableTargets) {
  RobotData data(model());
  std::mt19937_64 rng(21);
  double worst_p = 0, worst_r = 0;
  for (int i = 0; i < 20; ++i) {
    const Vector7d q_true = test::random_q(rng, 0.9);
    const Eigen::Isometry3d target = X_base_tcp(model(), data, q_true);
    const IkResult r = solve_ik(model(), data, target, home());
    ASSERT_TRUE(r.ok()) << i << ": " << r.message();
    const PoseError e = pose_error(X_base_tcp(model(), data, r.q), target);
    EXPECT_LT(e.position, 1e-5);
    EXPECT_LT(e.orientation, 1e-4);
    EXPECT_TRUE(((r.q - model().q_lower()).array() >= 0).all() && ((model().q_upper() - r.q).array() >= 0).all());
    worst_p = std::max(worst_p, e.position);
    worst_r = std::max(worst_r, e.orientation);
  }
  RecordProperty("worst_position_error_m", std::to_string(worst_p));
  RecordProperty("worst_orientation_error_rad", std::to_string(worst_r));
  EXPECT_LT(worst_p, 1e-3);                 // the bar: 1 mm ...
  EXPECT_LT(worst_r, 0.5 * M_PI / 180.0);  // ... and 0.5 deg
}

TEST(InverseKinematics, SeededNearASolutionStaysNearIt) {
  RobotData data(model());
  std::mt19937_64 rng(22);
  for (int i = 0; i < 20; ++i) {
    const Vector7d q_true = test::random_q(rng, 0.8);
    Vector7d delta = test::random_q(rng, 1.0);
    delta = 0.05 * delta / delta.norm();
    const Vector7d seed = q_true + delta;
    const IkResult r = solve_ik(model(), data, X_base_tcp(model(), data, q_true), seed);
    ASSERT_TRUE(r.ok()) << r.message();
    // q_true is a solution 0.05 from the seed; the nearest one can only be nearer.
    EXPECT_LE((r.q - seed).norm(), 0.05 + 1e-6) << i;
  }
}

TEST(InverseKinematics, MovesAlongTheSelfMotionTowardsTheCurrentConfiguration) {
  // Same target, current configurations on either side of the elbow's self-motion: each gets
  // the solution nearer to itself.
  RobotData data(model());
  const Eigen::Isometry3d target = X_base_tcp(model(), data, home());
  Vector7d a = home(), b = home();
  a[2] += 0.4;
  b[2] -= 0.4;
  const IkResult ra = solve_ik(model(), data, target, a);
  const IkResult rb = solve_ik(model(), data, target, b);
  ASSERT_TRUE(ra.ok() && rb.ok());
  EXPECT_LT((ra.q - a).norm(), (rb.q - a).norm());
  EXPECT_LT((rb.q - b).norm(), (ra.q - b).norm());
}

TEST(InverseKinematics, FarTargetIsUnreachable) {
  RobotData data(model());
  Eigen::Isometry3d target = X_base_tcp(model(), data, home());
  target.translation() = Eigen::Vector3d(1.5, 0.0, 0.3);
  const IkResult r = solve_ik(model(), data, target, home());
  EXPECT_EQ(r.status, IkStatus::unreachable) << r.message();
  EXPECT_FALSE(r.ok());
}

TEST(InverseKinematics, TargetOnlyReachableBeyondTheLimitsIsReportedSo) {
  // TCP pointing down just above the base: the elbow would have to fold by ~170 deg (limit 120).
  RobotData data(model());
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
  target.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()).toRotationMatrix();
  target.translation() = Eigen::Vector3d(0.05, 0.0, 0.06);
  const IkResult r = solve_ik(model(), data, target, home());
  EXPECT_EQ(r.status, IkStatus::joint_limits) << r.message();
}

TEST(InverseKinematics, Deterministic) {
  RobotData d1(model()), d2(model());
  std::mt19937_64 rng(23);
  const Vector7d q_true = test::random_q(rng, 0.9);
  const Eigen::Isometry3d target = X_base_tcp(model(), d1, q_true);
  const IkResult r1 = solve_ik(model(), d1, target, home());
  const IkResult r2 = solve_ik(model(), d2, target, home());
  ASSERT_TRUE(r1.ok());
  EXPECT_EQ(0, std::memcmp(r1.q.data(), r2.q.data(), sizeof(double) * 7));
}

}  // namespace
}  // namespace ersa::robot
