#include "operator/replay.hpp"

#include <filesystem>
#include <fstream>

#include "cell/cell_perception.hpp"
#include "cell/motion_recorder.hpp"
#include "ersa/dot.hpp"
#include "ersa/program_json.hpp"
#include "operator/programming_session.hpp"
#include "task/task_run.hpp"
#include "world/cell_robot_port.hpp"
#include "world/world.hpp"

namespace ersa::op {

namespace {
// The cell's robot port. When the robot moves or waits by itself (a command, a run) the arm
// leaves the last sample's pose: perception draws the world's arm again, as in the live session.
class ReplayPort : public RobotPort {
 public:
  ReplayPort(RobotPort& inner, cell::CellPerception& perception) : inner_(inner), perception_(perception) {}
  Pose current_pose() const override { return inner_.current_pose(); }
  MoveOutcome move_to(const Pose& target) override {
    perception_.clear_robot_pose();
    return inner_.move_to(target);
  }
  double now() const override { return inner_.now(); }
  void wait(double seconds) override {
    perception_.clear_robot_pose();
    inner_.wait(seconds);
  }
  std::string fault() const override { return inner_.fault(); }

 private:
  RobotPort& inner_;
  cell::CellPerception& perception_;
};
}  // namespace

Expected<ReplayResult> replay_session(const session::SessionLog& log, const task::Scenario& scenario,
                                      const SessionSettings& settings, const ReplayOptions& options) {
  if (log.samples.empty()) return Error{"session has no samples"};
  auto created = world::World::create(scenario);
  if (!created) return created.error();
  world::World& world = **created;
  ::task::TaskRun task_run(world, scenario);  // the set-up, the arrivals and the attendant, as in the live session
  {  // The log's q entries must be this robot's arm joints, in its order.
    const auto& m = world.robot_model();
    std::vector<std::string> names;
    for (int j : m.arm_joints()) names.push_back(m.joints()[static_cast<std::size_t>(j)].name);
    if (names != log.header.joints) {
      std::string a, b;
      for (const auto& n : log.header.joints) a += (a.empty() ? "" : ",") + n;
      for (const auto& n : names) b += (b.empty() ? "" : ",") + n;
      return Error{"the session's joints (" + a + ") are not the robot model's arm joints (" + b + ")"};
    }
  }
  world::CellRobotPort port(world, settings.motion);
  cell::CellPerceptionConfig pc = settings.perception;
  pc.seed = log.header.seed;
  cell::CellPerception perception(world, pc);
  ReplayPort replay_port(port, perception);
  ProgrammingSession session(replay_port, perception, world.robot_model(), world.X_world_base(), settings.session);

  auto q_of = [](const session::Sample& s) {
    robot::Vector7d q;
    for (int i = 0; i < 7; ++i) q[i] = s.q[i];
    return q;
  };
  world.set_joint_friction_enabled(false);
  world.reset_arm(q_of(log.samples.front()));
  std::unique_ptr<cell::MotionRecorder> motion;
  if (options.motion_rate_hz > 0) {
    motion = std::make_unique<cell::MotionRecorder>(options.motion_path, world, options.motion_rate_hz);
    world.set_step_observer([&motion](const world::World& w) { motion->sample(w); });
  }
  // The live session started its clock with the world; wait until the first sample's time.
  const double eps = 0.25 * world.dt();
  ReplayResult out;
  std::size_t b = 0;
  // A button comes at its own time, between two samples: the world steps to it (the arm on its way
  // to the next sample), so a command starts, and perceives, at the time it did live.
  auto press = [&](const session::ButtonPress& p) {
    while (world.time() + eps < p.t) world.step();
    session.on_button(p.button, p.t);
    ++out.buttons;
  };
  for (const session::Sample& s : log.samples) {
    world.arm().hold(q_of(s), world.time());
    for (; b < log.buttons.size() && log.buttons[b].t < s.t; ++b) {
      press(log.buttons[b]);
      world.arm().hold(q_of(s), world.time());  // the command may have moved the arm by itself
    }
    while (world.time() + eps < s.t) world.step();
    // A log with the gripper as a tool state (a converted recording) has no opening: the world's.
    const double* opening = std::get_if<double>(&s.gripper);
    perception.set_robot_pose(q_of(s), opening ? *opening : world.gripper_reading());
    session.on_sample(s);
    ++out.samples;
    if (options.progress) options.progress(s.t, log.samples.back().t);
  }
  for (; b < log.buttons.size(); ++b) press(log.buttons[b]);
  session.finish();
  if (motion) {
    world.set_step_observer({});
    if (!motion->close()) return Error{motion->error()};
  }
  out.program = session.programmer().program();
  out.feedback = session.feedback();
  out.program_versions = session.program_versions();
  for (const auto& g : session.gestures()) out.gestures += g.verdict == SegmentVerdict::Gesture;
  out.sim_time_s = world.time();
  out.physics_faults = world.fault_report();
  return out;
}

Expected<bool> write_program_outputs(const std::string& dir, const Program& program,
                                     const std::vector<FeedbackEvent>& feedback,
                                     const std::vector<ProgramVersion>& versions) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Error{dir + ": cannot create directory: " + ec.message()};
  auto saved = save_program_file(program, dir + "/program.json");
  if (!saved) return saved.error();
  {
    std::ofstream f(dir + "/program.dot");
    f << program_to_dot(program);
    if (!f) return Error{dir + "/program.dot: write failed"};
  }
  {
    std::ofstream f(dir + "/feedback.jsonl");
    for (const auto& e : feedback) f << to_json(e).dump() << "\n";
    if (!f) return Error{dir + "/feedback.jsonl: write failed"};
  }
  if (!versions.empty()) {
    std::ofstream f(dir + "/programs.jsonl");
    for (const auto& v : versions) f << program_version_line(v) << "\n";
    if (!f) return Error{dir + "/programs.jsonl: write failed"};
  }
  return true;
}

}  // namespace ersa::op
