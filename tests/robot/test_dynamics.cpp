#include <gtest/gtest.h>

#include "robot/dynamics.hpp"
#include "test_util.hpp"

namespace ersa::robot {
namespace {

using test::model;

// Oracle: potential and kinetic energy summed over all links with mass except the fixed base,
// from the Eigen tree walk (independent of KDL), fingers at `finger`.
double potential(RobotData& data, const Vector7d& q, double finger) {
  link_poses(model(), data, q, finger);
  double V = 0;
  for (size_t l = 0; l < model().links().size(); ++l) {
    const auto& in = model().links()[l].inertial;
    if (!in || static_cast<int>(l) == model().base_link()) continue;
    V += in->mass * 9.81 * (data.X_base_link[l] * in->p_link_com).z();
  }
  return V;
}

double kinetic(RobotData& data, const Vector7d& q, const Vector7d& qd) {
  const double h = 1e-6;
  std::vector<Eigen::Isometry3d> Xp, Xm;
  link_poses(model(), data, q + h * qd, 0.0);
  Xp = data.X_base_link;
  link_poses(model(), data, q - h * qd, 0.0);
  Xm = data.X_base_link;
  double T = 0;
  for (size_t l = 0; l < model().links().size(); ++l) {
    const auto& in = model().links()[l].inertial;
    if (!in || static_cast<int>(l) == model().base_link()) continue;
    const Eigen::Vector3d v = (Xp[l] * in->p_link_com - Xm[l] * in->p_link_com) / (2 * h);
    const Eigen::AngleAxisd aa(Xp[l].linear() * Xm[l].linear().transpose());
    const Eigen::Vector3d w = aa.angle() * aa.axis() / (2 * h);  // base axes
    const Eigen::Matrix3d R = 0.5 * (Xp[l].linear() + Xm[l].linear());
    const Eigen::Matrix3d I_base = R * in->I_com_link * R.transpose();
    T += 0.5 * in->mass * v.squaredNorm() + 0.5 * w.dot(I_base * w);
  }
  return T;
}

TEST(Dynamics, GravityTorquesAreTheGradientOfPotentialEnergy) {
  RobotData data(model());
  std::mt19937_64 rng(11);
  const double h = 1e-6;
  double worst = 0, largest = 0;
  for (int i = 0; i < 30; ++i) {
    const Vector7d q = test::random_q(rng);
    const Vector7d tau = gravity_torques(model(), data, q);
    // The lumped fingers are exact for any opening: the pair's COM does not move.
    const double finger = (i % 2) ? 0.0425 : 0.0;
    for (int k = 0; k < 7; ++k) {
      Vector7d qp = q, qm = q;
      qp[k] += h;
      qm[k] -= h;
      const double dV = (potential(data, qp, finger) - potential(data, qm, finger)) / (2 * h);
      worst = std::max(worst, std::abs(tau[k] - dV));
      largest = std::max(largest, std::abs(tau[k]));
    }
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_GT(largest, 20.0);  // not trivially zero
  // Arm straight up: only the off-axis camera (0.09 kg, 6 cm) loads the pitch joints.
  const Vector7d tau0 = gravity_torques(model(), data, Vector7d::Zero());
  EXPECT_LT(tau0.norm(), 0.1);
  EXPECT_NEAR(tau0[0], 0.0, 1e-12);
}

TEST(Dynamics, GravityTorquesWithinTheTorqueLimits) {
  RobotData data(model());
  std::mt19937_64 rng(12);
  for (int i = 0; i < 200; ++i) {
    const Vector7d tau = gravity_torques(model(), data, test::random_q(rng));
    EXPECT_TRUE((tau.cwiseAbs().array() < 0.5 * model().effort_limits().array()).all()) << tau.transpose();
  }
}

TEST(Dynamics, MassMatrixSymmetricPositiveDefiniteAndMatchesKineticEnergy) {
  RobotData data(model());
  std::mt19937_64 rng(13);
  double worst_rel = 0;
  for (int i = 0; i < 20; ++i) {
    const Vector7d q = test::random_q(rng);
    const Matrix7d M = mass_matrix(model(), data, q);
    EXPECT_LT((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-12);
    const Eigen::SelfAdjointEigenSolver<Matrix7d> es(M);
    EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
    const Vector7d qd = test::random_q(rng, 0.3);
    const double T = 0.5 * qd.dot(M * qd);
    worst_rel = std::max(worst_rel, std::abs(T - kinetic(data, q, qd)) / T);
  }
  EXPECT_LT(worst_rel, 1e-6);
}

TEST(Dynamics, CoriolisFromLagrangeEquations) {
  // c(q, qd) = dM/dt qd - 1/2 d(qd' M qd)/dq, by central differences of M.
  RobotData data(model());
  std::mt19937_64 rng(14);
  const double h = 1e-6;
  double worst = 0, largest = 0;
  for (int i = 0; i < 10; ++i) {
    const Vector7d q = test::random_q(rng);
    const Vector7d qd = test::random_q(rng, 0.5);
    const Matrix7d Mdot = (mass_matrix(model(), data, q + h * qd) - mass_matrix(model(), data, q - h * qd)) / (2 * h);
    Vector7d grad;
    for (int k = 0; k < 7; ++k) {
      Vector7d qp = q, qm = q;
      qp[k] += h;
      qm[k] -= h;
      grad[k] = 0.5 * (qd.dot(mass_matrix(model(), data, qp) * qd) - qd.dot(mass_matrix(model(), data, qm) * qd)) / (2 * h);
    }
    const Vector7d c = coriolis_torques(model(), data, q, qd);
    worst = std::max(worst, (c - (Mdot * qd - grad)).cwiseAbs().maxCoeff());
    largest = std::max(largest, c.cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_GT(largest, 0.01);
}

}  // namespace
}  // namespace ersa::robot
