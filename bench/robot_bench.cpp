// Cost of the per-step robot algorithms (FK, Jacobian, gravity, mass matrix) and of IK.
#include <benchmark/benchmark.h>

#include <random>

#include "robot/dynamics.hpp"
#include "robot/inverse_kinematics.hpp"

namespace {

using namespace ersa::robot;

const RobotModel& model() {
  static const RobotModel m = RobotModel::load(default_robot_urdf_path());
  return m;
}

Vector7d home() {
  Vector7d q;
  q << 0.0, -0.6, 0.0, 1.4, 0.0, -(M_PI - 2.0), 0.0;
  return q;
}

void BM_ForwardKinematicsTcp(benchmark::State& state) {
  RobotData data(model());
  const Vector7d q = home();
  for (auto _ : state) benchmark::DoNotOptimize(X_base_tcp(model(), data, q));
}
BENCHMARK(BM_ForwardKinematicsTcp);

void BM_LinkPosesAll(benchmark::State& state) {
  RobotData data(model());
  const Vector7d q = home();
  for (auto _ : state) {
    link_poses(model(), data, q, 0.02);
    benchmark::DoNotOptimize(data.X_base_link.data());
  }
}
BENCHMARK(BM_LinkPosesAll);

void BM_Jacobian(benchmark::State& state) {
  RobotData data(model());
  const Vector7d q = home();
  Matrix67d J;
  for (auto _ : state) {
    tcp_jacobian(model(), data, q, J);
    benchmark::DoNotOptimize(J.data());
  }
}
BENCHMARK(BM_Jacobian);

void BM_GravityTorques(benchmark::State& state) {
  RobotData data(model());
  const Vector7d q = home();
  for (auto _ : state) benchmark::DoNotOptimize(gravity_torques(model(), data, q));
}
BENCHMARK(BM_GravityTorques);

void BM_MassMatrix(benchmark::State& state) {
  RobotData data(model());
  const Vector7d q = home();
  for (auto _ : state) benchmark::DoNotOptimize(mass_matrix(model(), data, q));
}
BENCHMARK(BM_MassMatrix);

// IK to a target 5 cm / 10 deg away from the current pose (a typical Cartesian goal).
void BM_InverseKinematicsNearby(benchmark::State& state) {
  RobotData data(model());
  const Vector7d q = home();
  const Eigen::Isometry3d target = X_base_tcp(model(), data, q) * Eigen::Translation3d(0.03, -0.02, 0.03) *
                                   Eigen::AngleAxisd(0.17, Eigen::Vector3d::UnitZ());
  for (auto _ : state) benchmark::DoNotOptimize(solve_ik(model(), data, target, q));
}
BENCHMARK(BM_InverseKinematicsNearby);

// IK to random reachable targets from the home configuration (restarts included).
void BM_InverseKinematicsRandom(benchmark::State& state) {
  RobotData data(model());
  std::mt19937_64 rng(5);
  std::vector<Eigen::Isometry3d> targets;
  for (int i = 0; i < 64; ++i) {
    Vector7d q;
    for (int k = 0; k < 7; ++k)
      q[k] = 0.9 * model().q_upper()[k] * (2.0 * static_cast<double>(rng() >> 11) / 9007199254740992.0 - 1.0);
    targets.push_back(X_base_tcp(model(), data, q));
  }
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(solve_ik(model(), data, targets[i++ % targets.size()], home()));
}
BENCHMARK(BM_InverseKinematicsRandom);

}  // namespace

BENCHMARK_MAIN();
