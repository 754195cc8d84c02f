// The seam a lab fills with its own robot: the ERSA engine (ersa::core) runs a taught program
// against a RobotPort and a PerceptionPort. Here both are a stand-in, so the example runs
// anywhere: a "robot" whose TCP moves in straight lines at a fixed speed (time advances with the
// distance) and a "camera" that sees one object at a time in a pick-up area. Replace StandInRobot
// with calls to your driver (FRI, ROS, ...) and StandInCamera with your detector.
//
//   real_robot PROGRAM.json CLASS...      e.g. real_robot dip_or_place.json dip place dip
#include <cmath>
#include <cstdio>
#include <deque>
#include <functional>
#include <string>

#include "ersa/interpreter.hpp"
#include "ersa/program_json.hpp"
#include "ersa/validator.hpp"

namespace {

class StandInRobot : public ersa::RobotPort {
 public:
  explicit StandInRobot(ersa::Pose start) : pose_(start) {}
  ersa::Pose current_pose() const override { return pose_; }
  ersa::MoveOutcome move_to(const ersa::Pose& target) override {
    const Eigen::Vector3d p = target.X_world_tcp.translation();
    if (p.norm() > kReach_m || p.z() < 0.0) return ersa::MoveOutcome::Unreachable;  // outside the workspace
    t_ += (p - pose_.X_world_tcp.translation()).norm() / kSpeed_mps + (target.tool != pose_.tool ? kGripper_s : 0.0);
    pose_ = target;
    if (on_moved) on_moved(pose_);
    return ersa::MoveOutcome::Reached;
  }
  double now() const override { return t_; }
  void wait(double seconds) override { t_ += seconds; }
  std::function<void(const ersa::Pose&)> on_moved;  // what a camera watching the gripper sees happen

 private:
  static constexpr double kReach_m = 1.1, kSpeed_mps = 0.25, kGripper_s = 0.5;
  ersa::Pose pose_;
  double t_ = 0.0;
};

// Sees the next object of a queue lying in the pick-up area, until the gripper closes on it;
// once the gripper opens again the object is dealt with (placed, or dipped and put back, then
// taken away by the attendant as in the study) and the next one lies there.
class StandInCamera : public ersa::PerceptionPort {
 public:
  StandInCamera(StandInRobot& robot, std::deque<std::string> classes, Eigen::Vector3d p_world_pickup)
      : robot_(robot), classes_(std::move(classes)), p_world_pickup_(p_world_pickup) {
    robot.on_moved = [this](const ersa::Pose& p) { update(p); };
  }
  ersa::PerceptionResult perceive() override {
    ersa::PerceptionResult r;
    // The wrist camera looks along the TCP's z axis (optical frame: z forward, y down).
    r.X_world_camera = robot_.current_pose().X_world_tcp;
    if (!classes_.empty() && !held_) {
      ersa::Detection d;
      d.object_class = classes_.front();
      d.X_world_object = Eigen::Translation3d(p_world_pickup_) * Eigen::Isometry3d::Identity();
      d.symmetry_angle = d.object_class == "dip" ? 0.0 : M_PI / 2;  // cylinder, cube
      r.detections.push_back(d);
    }
    return r;
  }

 private:
  void update(const ersa::Pose& p) {
    const double from_pickup = (p.X_world_tcp.translation() - p_world_pickup_).head<2>().norm();
    if (!held_ && p.tool == ersa::ToolState::Closed && from_pickup < 0.03 && !classes_.empty()) held_ = true;
    if (held_ && p.tool == ersa::ToolState::Open) held_ = false, classes_.pop_front();
  }
  const StandInRobot& robot_;
  std::deque<std::string> classes_;
  Eigen::Vector3d p_world_pickup_;
  bool held_ = false;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: real_robot PROGRAM.json [CLASS...]\n");
    return 2;
  }
  auto program = ersa::load_program_file(argv[1]);
  if (!program) {
    std::fprintf(stderr, "real_robot: %s\n", program.error().message.c_str());
    return 2;
  }
  const auto diagnostics = ersa::validate(*program);
  for (const auto& d : diagnostics) std::printf("validator: %s %s\n", std::string(ersa::to_string(d.severity)).c_str(), d.message.c_str());
  if (ersa::has_errors(diagnostics)) return 1;

  std::deque<std::string> classes;
  for (int i = 2; i < argc; ++i) classes.emplace_back(argv[i]);
  // Start above the table, gripper down (x axis turned by pi), as the study's robot.
  const ersa::Pose start = ersa::make_pose({0.5, 0.05, 0.5}, Eigen::Quaterniond(0, 1, 0, 0), ersa::ToolState::Open);
  StandInRobot robot(start);
  StandInCamera camera(robot, classes, {0.5, 0.0, 0.03});
  ersa::ExecutionState state = ersa::make_execution_state(*program, robot.current_pose());
  ersa::RunOptions options;
  options.idle_timeout = 5.0;  // s of robot time without a transition: the queue is done
  const auto result = ersa::run(*program, state, robot, camera, options, [&](const ersa::StepRecord& r) {
    std::printf("t=%7.2f s  %-20s -> %-20s %s\n", r.t, program->states()[r.from].name.c_str(),
                program->states()[r.to].name.c_str(), std::string(ersa::to_string(r.outcome)).c_str());
  });
  std::printf("end: %s (%s) after %zu transitions\n", std::string(ersa::to_string(result.end)).c_str(),
              result.message.c_str(), result.trace.size());
  return result.end == ersa::RunEnd::Final || result.end == ersa::RunEnd::Idle ? 0 : 1;
}
