#include "operator/programming_session.hpp"

#include "ersa/programmer_gestures.hpp"
#include "ersa/stage_clock.hpp"
#include "robot/kinematics.hpp"

namespace ersa::op {

const std::vector<FeedbackEvent> ProgrammingSession::kEmpty;

// The robot as the programmer sees it: the pose of the last joint-state sample (so live and
// replay see bit-identical poses for buttons), until the robot moves by itself; everything else
// goes to the cell's port.
class ProgrammingSession::SampledRobot : public RobotPort {
 public:
  explicit SampledRobot(RobotPort& inner) : inner_(inner) {}
  Pose current_pose() const override {
    Pose p = inner_.current_pose();
    if (sampled_) p.X_world_tcp = *sampled_;
    return p;
  }
  MoveOutcome move_to(const Pose& target) override {
    sampled_.reset();
    return inner_.move_to(target);
  }
  double now() const override { return inner_.now(); }
  void wait(double seconds) override { inner_.wait(seconds); }
  void set_sampled(const Eigen::Isometry3d& X) { sampled_ = X; }

 private:
  RobotPort& inner_;
  std::optional<Eigen::Isometry3d> sampled_;
};

ProgrammingSession::ProgrammingSession(RobotPort& robot, PerceptionPort& perception, const robot::RobotModel& model,
                                       const Eigen::Isometry3d& X_world_base, ProgrammingSessionConfig config)
    : robot_(robot),
      perception_(perception),
      model_(model),
      data_(model),
      X_world_base_(X_world_base),
      config_(std::move(config)),
      sampled_(std::make_unique<SampledRobot>(robot)),
      recognizer_(config_.recognizer, config_.interface.gestures()) {}

ProgrammingSession::~ProgrammingSession() = default;

const std::vector<FeedbackEvent>& ProgrammingSession::feedback() const {
  return programmer_ ? programmer_->feedback() : kEmpty;
}

std::vector<FeedbackEvent> ProgrammingSession::take_new() {
  std::vector<FeedbackEvent> out;
  if (!programmer_) return out;
  const auto& all = programmer_->feedback();
  for (std::size_t i = feedback_seen_; i < all.size(); ++i) out.push_back(all[i]);
  feedback_seen_ = all.size();
  return out;
}

void ProgrammingSession::after_command(const Command& c, const CommandResult& r) {
  // The robot moved by itself: the joint stream jumps; restart the segmentation.
  const bool robot_moved = c.kind == CommandKind::Restore || c.kind == CommandKind::Gripper ||
                           c.kind == CommandKind::Run || c.kind == CommandKind::Undo;
  if (robot_moved && r.applied) recognizer_.reset();
  if (r.applied) add_program_version(versions_, c.t.value_or(robot_.now()), programmer_->program());
}

std::vector<FeedbackEvent> ProgrammingSession::on_sample(const session::Sample& s) {
  stage::Scope stage(stage::Stage::Recognizer);
  robot::Vector7d q;
  for (int i = 0; i < 7; ++i) q[i] = s.q[i];
  const Eigen::Isometry3d X = X_world_base_ * robot::X_base_tcp(model_, data_, q);
  sampled_->set_sampled(X);
  if (!programmer_) {
    programmer_ = std::make_unique<Programmer>(*sampled_, perception_, config_.programmer);
    feedback_seen_ = 0;
    add_program_version(versions_, s.t, programmer_->program());
  }
  for (const GestureEvent& e : recognizer_.push({s.t, X, q[6]})) {
    stage::Scope programmer(stage::Stage::Programmer);
    gestures_.push_back(e);
    auto cmd = command_for_gesture(e, config_.interface);
    auto r = apply_gesture(*programmer_, e, config_.interface);
    if (cmd && r) after_command(*cmd, *r);
  }
  return take_new();
}

std::vector<FeedbackEvent> ProgrammingSession::on_button(const std::string& button, double t) {
  if (!programmer_) return {};
  if (const auto k = command_kind_from_button(button)) return on_button(*k, t);
  programmer_->emit({FeedbackKind::Warning, t, feedback::kUnknownButton, "unknown button " + button, UnknownButton{button}});
  return take_new();
}

std::vector<FeedbackEvent> ProgrammingSession::on_button(CommandKind command, double t) {
  if (!programmer_) return {};
  stage::Scope stage(stage::Stage::Programmer);
  if (!config_.interface.by_button(command)) {
    const std::string b(button_name(command));
    const auto g = config_.interface.gesture_for(command);
    std::string said = b;
    for (const CommandNames& n : kCommands)
      if (n.kind == command) said = n.spoken;
    programmer_->emit({FeedbackKind::Warning, t, feedback::kButtonNotInInterface,
                       "button " + b + " is not in use: this interface gives " + said + " by " +
                           (g ? "the gesture " + spoken_gesture(*g) : std::string("no button")),
                       UnknownButton{b}});
    return take_new();
  }
  Command cmd = Command::make(command);
  cmd.t = t;
  const CommandResult r = programmer_->apply(cmd);
  after_command(cmd, r);
  return take_new();
}

std::vector<FeedbackEvent> ProgrammingSession::finish() {
  for (const GestureEvent& e : recognizer_.finish()) gestures_.push_back(e);
  return take_new();
}

}  // namespace ersa::op
