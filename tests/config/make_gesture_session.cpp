// Writes a session log (JSON Lines) of one gesture made by the arm: the test data generator's TCP
// path (tests/ersa/gesture_generator) placed at a reachable pose and turned into joint angles by
// the robot's IK, so `ersa recognize` sees it only through the joints, as it sees a recording.
//   make_gesture_session OUT.jsonl KIND [SEED]      (KIND: pin_down, twist_cw, circle, ...)
#include <cstdlib>
#include <iostream>
#include <string>

#include "ersa/session_log.hpp"
#include "gesture_generator.hpp"
#include "robot/inverse_kinematics.hpp"
#include "robot/kinematics.hpp"
#include "robot/robot_data.hpp"
#include "robot/robot_model.hpp"

int main(int argc, char** argv) {
  using namespace ersa;
  if (argc < 3) {
    std::cerr << "usage: make_gesture_session OUT.jsonl KIND [SEED]\n";
    return 2;
  }
  const auto kind = gesture_kind_from_string(argv[2]);
  if (!kind) {
    std::cerr << "unknown gesture kind '" << argv[2] << "'\n";
    return 2;
  }
  const std::uint64_t seed = argc > 3 ? std::strtoull(argv[3], nullptr, 10) : 1;
  const auto model = robot::RobotModel::load(robot::default_robot_urdf_path());
  robot::RobotData data(model);
  robot::Vector7d q;
  q << 0.0, 0.6, 0.0, -1.3, 0.0, 1.24, 0.0;  // gripper down above the table, well inside the workspace
  const Eigen::Isometry3d X_base_start = robot::X_base_tcp(model, data, q);

  testing::GeneratorConfig gc;
  gc.tremor_scale = 0.5;
  testing::GestureGenerator gen(seed, gc);
  const auto traj = gen.gesture(*kind);
  const Eigen::Isometry3d X_first = traj.samples.front().X_world_tcp;

  session::Header h;
  h.rate_hz = gc.rate_hz;
  h.source = "converted";
  h.seed = seed;
  auto w = session::SessionWriter::open(argv[1], h);
  if (!w) {
    std::cerr << w.error().message << "\n";
    return 2;
  }
  for (const auto& s : traj.samples) {
    // The generator's motion relative to its first pose, applied at the start pose; the last
    // joint's excursion (twists) about the tool axis.
    Eigen::Isometry3d X = X_base_start * (X_first.inverse() * s.X_world_tcp);
    X.linear() = X_base_start.linear() * Eigen::AngleAxisd(s.q_last - traj.samples.front().q_last, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const auto ik = robot::solve_ik(model, data, X, q);
    if (!ik.ok()) {
      std::cerr << "IK failed at t=" << s.t << ": " << ik.message() << "\n";
      return 1;
    }
    q = ik.q;
    session::Sample out;
    out.t = s.t;
    for (int i = 0; i < 7; ++i) out.q[static_cast<std::size_t>(i)] = q[i];
    w->write(out);
  }
  return 0;
}
