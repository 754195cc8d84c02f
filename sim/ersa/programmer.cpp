#include "ersa/programmer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "ersa/validator.hpp"

namespace ersa {

namespace {

// The paper's words for each command, used in messages.
std::string_view spoken(CommandKind k) {
  for (const CommandNames& c : kCommands)
    if (c.kind == k) return c.spoken;
  return "?";
}

std::array<double, 3> xyz(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }

int last_transition(const ProgramSpec& spec) { return static_cast<int>(spec.transitions.size()) - 1; }

std::string mm(double metres) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0f mm", metres * 1000.0);
  return buf;
}

std::string deg(double rad) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f deg", rad * 180.0 / M_PI);
  return buf;
}

}  // namespace

struct Programmer::Ctx {
  const Command& cmd;
  double t = 0.0;
  CommandResult result;
  std::string what;  // short description for the undo stack

  // Every payload names the command that gave the event.
  void add(FeedbackKind kind, std::string code, std::string message, FeedbackData data = CommandNote{}) {
    std::visit([&](auto& p) { if constexpr (requires { p.command; }) p.command = cmd.kind; }, data);
    result.events.push_back({kind, t, std::move(code), std::move(message), std::move(data)});
  }
  void applied(std::string message, FeedbackData data) {
    result.applied = true;
    add(FeedbackKind::Applied, std::string(to_string(cmd.kind)), std::move(message), std::move(data));
  }
  void warn(const char* code, std::string message, FeedbackData data = CommandNote{}) {
    add(FeedbackKind::Warning, code, std::string(spoken(cmd.kind)) + ": " + message, std::move(data));
  }
  void refuse(const char* code, std::string message, FeedbackData data = CommandNote{}) {
    result.applied = false;
    add(FeedbackKind::Refused, code, std::string(spoken(cmd.kind)) + " refused: " + message, std::move(data));
  }
  bool refused() const {
    for (const auto& e : result.events)
      if (e.kind == FeedbackKind::Refused) return true;
    return false;
  }
};

Programmer::Programmer(RobotPort& robot, PerceptionPort& perception, ProgrammerConfig config)
    : robot_(robot), perception_(perception), config_(std::move(config)) {
  spec_.name = config_.program_name;
  spec_.description = "Taught by demonstration (haptic gestures and buttons).";
  p_prev_ = robot_.current_pose();
  spec_.states.push_back({config_.initial_state_name, p_prev_.X_world_tcp.translation()});
  spec_.initial_state = 0;
  spec_.variables = 0;
  current_ = 0;
}

void Programmer::restore_snapshot(const Snapshot& s) {
  spec_ = s.spec;
  current_ = s.current;
  p_prev_ = s.p_prev;
  d_ = s.d;
  pending_ = s.pending;
  k_ = s.k;
  demo_ = s.demo;
  loop_ = s.loop;
  offered_ = s.offered;
}

std::vector<TransitionId> Programmer::demonstrated() const {
  std::vector<TransitionId> ids;
  for (const DemoStep& s : demo_) ids.push_back(s.transition);
  return ids;
}

std::string Programmer::state_name(StateId q) const {
  if (q >= 0 && q < static_cast<StateId>(spec_.states.size())) return spec_.states[q].name;
  return "#" + std::to_string(q);
}

std::string Programmer::input_name(const Input& in) const {
  switch (in.kind) {
    case InputKind::Epsilon: return "epsilon";
    case InputKind::NoObject: return "s0";
    case InputKind::Branch:
      if (in.sigma >= 0 && in.sigma < static_cast<int>(spec_.inputs.size())) return spec_.inputs[in.sigma].name;
      return "sigma#" + std::to_string(in.sigma);
  }
  return "?";
}

CommandResult Programmer::apply(const Command& command) {
  Ctx c{command, command.t.value_or(robot_.now()), {}, {}};
  const ToolState tool_at_from = p_prev_.tool;
  const std::size_t transitions_before = spec_.transitions.size();
  switch (command.kind) {
    case CommandKind::AbsoluteMove:
    case CommandKind::RelativeMove:
    case CommandKind::ObjectRelativeMove: move_command(c); break;
    case CommandKind::Save: save_command(c); break;
    case CommandKind::Restore: restore_command(c); break;
    case CommandKind::Gripper: gripper_command(c); break;
    case CommandKind::Link: link_command(c); break;
    case CommandKind::Branch: branch_command(c); break;
    case CommandKind::Variable: variable_command(c); break;
    case CommandKind::Undo: undo_command(c); break;
    case CommandKind::Run: run_command(c); break;
    case CommandKind::RollLoop: roll_loop_command(c); break;
  }
  // The demonstration loops are looked for in: transitions taught one after the other. A link or
  // a RUN (the current state jumps) ends it.
  if (c.result.applied) {
    switch (command.kind) {
      case CommandKind::AbsoluteMove:
      case CommandKind::RelativeMove:
      case CommandKind::ObjectRelativeMove:
      case CommandKind::Save:
      case CommandKind::Restore:
      case CommandKind::Gripper:
        if (spec_.transitions.size() == transitions_before + 1) note_transition(c, tool_at_from);
        break;
      case CommandKind::Link:
      case CommandKind::Run:
        demo_.clear();
        loop_.reset();
        break;
      default: break;
    }
  }
  for (const auto& e : c.result.events) feedback_.push_back(e);
  return std::move(c.result);
}

// ---------------------------------------------------------------------------------------------
// Building blocks

bool Programmer::check_determinism(Ctx& c, const Input& in) {
  std::vector<std::string> inputs_here;
  for (TransitionId id = 0; id < static_cast<TransitionId>(spec_.transitions.size()); ++id) {
    const Transition& t = spec_.transitions[id];
    if (t.from != current_) continue;
    if (t.input == in) {
      c.refuse(feedback::kDuplicateInput,
               "state " + state_name(current_) + " already has a transition for input " + input_name(in) + " (to " +
                   state_name(t.to) + "); a second one would make the program non-deterministic",
               Nondeterminism{.state = state_name(current_), .input = input_name(in), .existing_transition = id});
      return false;
    }
    if (t.input.kind == InputKind::Epsilon) {
      c.refuse(feedback::kEpsilonBesideInput,
               "state " + state_name(current_) + " has an epsilon transition (to " + state_name(t.to) +
                   "), which always fires, so a transition for " + input_name(in) +
                   " would make the program non-deterministic",
               Nondeterminism{.state = state_name(current_), .input = input_name(in), .existing_transition = id});
      return false;
    }
    inputs_here.push_back(input_name(t.input));
  }
  if (in.kind == InputKind::Epsilon && !inputs_here.empty()) {
    std::string list;
    for (const auto& s : inputs_here) list += (list.empty() ? "" : ", ") + s;
    c.refuse(feedback::kEpsilonBesideInput,
             "state " + state_name(current_) + " already has transitions for inputs (" + list +
                 "); a transition without an input beside them would make the program non-deterministic. "
                 "Press BRANCH first, so the new transition requires what is seen now",
             Nondeterminism{.state = state_name(current_), .inputs = inputs_here});
    return false;
  }
  return true;
}

std::string Programmer::new_state_name(Ctx& c) {
  auto taken = [&](const std::string& n) {
    for (const State& s : spec_.states)
      if (s.name == n) return true;
    return false;
  };
  if (!c.cmd.label.empty()) {
    if (taken(c.cmd.label)) {
      c.refuse(feedback::kDuplicateName, "a state named \"" + c.cmd.label + "\" already exists");
      return {};
    }
    return c.cmd.label;
  }
  for (std::size_t i = spec_.states.size();; ++i) {
    std::string n = config_.state_prefix + std::to_string(i);
    if (!taken(n)) return n;
  }
}

StateId Programmer::add_transition(Ctx& c, const Update& u, std::optional<StateId> to) {
  const Input in = pending_ ? pending_->input : Input::epsilon();
  StateId target;
  if (to) {
    target = *to;
  } else {
    std::string name = new_state_name(c);
    if (name.empty()) return -1;  // refused
    spec_.states.push_back({name, robot_.current_pose().X_world_tcp.translation()});
    target = static_cast<StateId>(spec_.states.size() - 1);
  }
  Transition t;
  t.from = current_;
  t.to = target;
  t.input = in;
  t.update = u;
  t.from_ref = state_name(current_);
  t.to_ref = state_name(target);
  spec_.transitions.push_back(t);
  pending_.reset();
  current_ = target;
  return target;
}

void Programmer::warn_unrecorded_motion(Ctx& c, const Pose& state_pose, StateId q, const Pose& robot_pose,
                                        const char* what) {
  const double dp = translation_distance(state_pose.X_world_tcp, robot_pose.X_world_tcp);
  const double dr = rotation_distance(state_pose.X_world_tcp, robot_pose.X_world_tcp);
  if (dp <= config_.unrecorded_motion_m && dr <= config_.unrecorded_motion_rad) return;
  c.warn(feedback::kUnrecordedMotion,
         "the arm is " + mm(dp) + " / " + deg(dr) + " away from where state " + state_name(q) +
             " was reached, and that motion is not in the program; " + what +
             " (make a move command first to record it)",
         UnrecordedMotion{.translation_m = dp, .rotation_rad = dr});
}

void Programmer::warn_new_restore_diagnostics(Ctx& c, const Program& before) {
  if (!config_.warn_restore_before_save) return;  // the switch a study can turn off
  std::set<TransitionId> old;
  for (const Diagnostic& d : validate(before))
    if (d.code == diag::kRestoreBeforeSave && d.transition) old.insert(*d.transition);
  const Program after(spec_);
  for (const Diagnostic& d : validate(after)) {
    if (d.code != diag::kRestoreBeforeSave || !d.transition || old.count(*d.transition)) continue;
    const Transition& t = spec_.transitions[*d.transition];
    c.warn(feedback::kRestoreNotSaved,
           "restore of variable " + std::to_string(t.update.variable) + " which is not saved on every path (to state " +
               state_name(t.from) + ")",
           RestoreNotSaved{.variable = t.update.variable, .transition = *d.transition, .state = state_name(t.from),
                           .diagnostic = d.message});
  }
}

// ---------------------------------------------------------------------------------------------
// Commands

void Programmer::move_command(Ctx& c) {
  const CommandKind kind = c.cmd.kind;
  const Pose robot_now = robot_.current_pose();
  const Pose p_now{c.cmd.X_world_tcp.value_or(robot_now.X_world_tcp), robot_now.tool};
  Update u;
  if (kind == CommandKind::ObjectRelativeMove) {
    if (!pending_ || !pending_->X_world_object) {
      c.refuse(feedback::kNoObjectBranch,
               pending_ ? "the pending branch saw no object (s0), so there is no object to move relative to"
                        : "a move relative to an object needs a pending branch with an object: press BRANCH while "
                          "the camera sees it");
      return;
    }
    if (c.cmd.pointed) {
      // The approach axis (tool z) from the TCP: the object must lie ahead on it.
      const Eigen::Vector3d d = pending_->X_world_object->translation() - p_now.X_world_tcp.translation();
      const Eigen::Vector3d z = p_now.X_world_tcp.linear().col(2);
      const double along = d.dot(z), miss = along > 0 ? (d - along * z).norm() : d.norm();
      if (miss > config_.point_max_miss_m) {
        c.refuse(feedback::kNotPointedAt, "the gripper points " + std::to_string(int(std::lround(1000 * miss))) +
                                              " mm past the " + pending_->object_class +
                                              " object of the pending branch: aim the gripper at it, then nod");
        return;
      }
    }
    u = Update::relative_to_object(Pose{pending_->X_world_object->inverse() * p_now.X_world_tcp, p_now.tool});
  } else if (kind == CommandKind::RelativeMove) {
    u = Update::relative(Pose{p_prev_.X_world_tcp.inverse() * p_now.X_world_tcp, p_now.tool});
  } else {
    u = Update::absolute(p_now);
  }
  const Input in = pending_ ? pending_->input : Input::epsilon();
  if (!check_determinism(c, in)) return;
  const StateId from = current_;
  Snapshot before = snapshot();
  const StateId to = add_transition(c, u, std::nullopt);
  if (c.refused()) return restore_snapshot(before);
  p_prev_ = p_now;  // the pose the new state is reached with (also in execution)
  spec_.states[to].taught_position = p_now.X_world_tcp.translation();
  undo_.push_back({kind, std::move(before), robot_now, std::string(spoken(kind)) + " to " + state_name(to)});
  c.applied(std::string(spoken(kind)) + ": new state " + state_name(to),
            TransitionTaught{.from = state_name(from), .to = state_name(to), .input = input_name(in), .update = u.kind,
                             .transition = last_transition(spec_),
                             .position = xyz(p_now.X_world_tcp.translation())});
}

void Programmer::save_command(Ctx& c) {
  const Input in = pending_ ? pending_->input : Input::epsilon();
  if (!check_determinism(c, in)) return;
  const Pose robot_now = robot_.current_pose();
  Snapshot before = snapshot();
  const StateId from = current_;
  const int k = k_;
  const StateId to = add_transition(c, Update::save(k), std::nullopt);
  if (c.refused()) return restore_snapshot(before);
  // Execution saves p_a, the pose the state was reached with; p_a is unchanged by a save.
  if (static_cast<int>(d_.size()) < k) d_.resize(static_cast<std::size_t>(k));
  d_[static_cast<std::size_t>(k - 1)] = p_prev_;
  spec_.variables = std::max(spec_.variables, k);
  undo_.push_back({CommandKind::Save, std::move(before), robot_now, "save of variable " + std::to_string(k)});
  c.applied("save: pose variable " + std::to_string(k) + " <- pose of state " + state_name(from) + ", new state " +
                state_name(to),
            TransitionTaught{.from = state_name(from), .to = state_name(to), .input = input_name(in),
                             .update = UpdateKind::Save, .transition = last_transition(spec_), .variable = k});
  warn_unrecorded_motion(c, p_prev_, from, robot_now, "the save stores the pose the state was reached with, not the arm's pose");
}

void Programmer::restore_command(Ctx& c) {
  const Input in = pending_ ? pending_->input : Input::epsilon();
  if (!check_determinism(c, in)) return;
  if (new_state_name(c).empty()) return;  // refused before the robot moves
  const Pose robot_now = robot_.current_pose();
  const int k = k_;
  const Program program_before(spec_);
  const bool set = k <= static_cast<int>(d_.size()) && d_[static_cast<std::size_t>(k - 1)].has_value();
  bool moved = false;
  if (set) {
    const Pose target = *d_[static_cast<std::size_t>(k - 1)];
    const MoveOutcome m = robot_.move_to(target);
    if (m != MoveOutcome::Reached) {
      c.refuse(feedback::kMoveFailed, "the robot could not move to pose variable " + std::to_string(k) + " (" +
                                          std::string(to_string(m)) + ")",
               MoveFailed{.variable = k, .outcome = m});
      return;
    }
    moved = true;
  }
  Snapshot before = snapshot();
  const StateId from = current_;
  const StateId to = add_transition(c, Update::restore(k), std::nullopt);
  if (c.refused()) {
    restore_snapshot(before);
    if (moved) robot_.move_to(robot_now);
    return;
  }
  spec_.variables = std::max(spec_.variables, k);
  if (static_cast<int>(d_.size()) < spec_.variables) d_.resize(static_cast<std::size_t>(spec_.variables));
  if (set) {
    p_prev_ = *d_[static_cast<std::size_t>(k - 1)];
  } else {
    p_prev_ = robot_now;  // nothing to move to: teaching continues from where the arm is
  }
  spec_.states[to].taught_position = robot_.current_pose().X_world_tcp.translation();
  undo_.push_back({CommandKind::Restore, std::move(before), robot_now, "restore of variable " + std::to_string(k)});
  c.applied(std::string("restore: ") + (set ? "moving to" : "(not moving)") + " pose variable " + std::to_string(k) +
                ", new state " + state_name(to),
            TransitionTaught{.from = state_name(from), .to = state_name(to), .input = input_name(in),
                             .update = UpdateKind::Restore, .transition = last_transition(spec_), .variable = k,
                             .moved = moved});
  if (!set)
    c.warn(feedback::kVariableNotSet,
           "pose variable " + std::to_string(k) +
               " has no value yet, so the robot stays where it is; in execution this restore fails unless a save "
               "comes first",
           VariableNotSet{.variable = k});
  warn_new_restore_diagnostics(c, program_before);
}

void Programmer::gripper_command(Ctx& c) {
  const Input in = pending_ ? pending_->input : Input::epsilon();
  if (!check_determinism(c, in)) return;
  if (new_state_name(c).empty()) return;  // refused before the robot moves
  const Pose robot_now = robot_.current_pose();
  const ToolState tool = toggled(p_prev_.tool);
  const MoveOutcome m = robot_.move_to(Pose{robot_now.X_world_tcp, tool});
  if (m != MoveOutcome::Reached) {
    c.refuse(feedback::kMoveFailed, "the gripper did not " + std::string(tool == ToolState::Closed ? "close" : "open") +
                                        " (" + std::string(to_string(m)) + ")",
             MoveFailed{.outcome = m});
    return;
  }
  Snapshot before = snapshot();
  const StateId from = current_;
  const StateId to = add_transition(c, Update::tool(tool), std::nullopt);
  if (c.refused()) {
    restore_snapshot(before);
    robot_.move_to(robot_now);
    return;
  }
  const Pose state_pose = before.p_prev;
  p_prev_ = Pose{state_pose.X_world_tcp, tool};
  undo_.push_back({CommandKind::Gripper, before, robot_now, "gripper " + std::string(to_string(tool))});
  c.applied("gripper: " + std::string(tool == ToolState::Closed ? "close" : "open") + ", new state " + state_name(to),
            TransitionTaught{.from = state_name(from), .to = state_name(to), .input = input_name(in),
                             .update = UpdateKind::Relative, .transition = last_transition(spec_), .tool = tool});
  warn_unrecorded_motion(c, state_pose, from, robot_now, "in execution the gripper acts at the pose the state was reached with");
}

void Programmer::link_command(Ctx& c) {
  const Eigen::Vector3d centre = c.cmd.p_world_circle_center.value_or(robot_.current_pose().X_world_tcp.translation());
  // Nearest state; states within the tie tolerance of the nearest are one place (a hand cannot
  // circle a state more precisely than that), and the earliest taught of them is meant.
  double d_min = -1.0;
  for (StateId q = 0; q < static_cast<StateId>(spec_.states.size()); ++q) {
    if (q == current_ || !spec_.states[q].taught_position) continue;
    const double dist = (*spec_.states[q].taught_position - centre).norm();
    if (d_min < 0 || dist < d_min) d_min = dist;
  }
  StateId best = -1;
  double best_d = 0.0;
  for (StateId q = 0; q < static_cast<StateId>(spec_.states.size()) && d_min >= 0; ++q) {
    if (q == current_ || !spec_.states[q].taught_position) continue;
    const double dist = (*spec_.states[q].taught_position - centre).norm();
    if (dist <= d_min + config_.link_tie_tolerance_m) {
      best = q, best_d = dist;
      break;
    }
  }
  if (best < 0) {
    c.refuse(feedback::kNoLinkTarget, "there is no other state to link to");
    return;
  }
  const Input in = pending_ ? pending_->input : Input::epsilon();
  if (!check_determinism(c, in)) return;
  const Program program_before(spec_);
  Snapshot before = snapshot();
  const StateId from = current_;
  // In execution a link moves nothing: p_a (and so p_prev) is unchanged.
  add_transition(c, Update::tool(p_prev_.tool), best);
  undo_.push_back({CommandKind::Link, std::move(before), robot_.current_pose(),
                   "link " + state_name(from) + " -> " + state_name(best)});
  c.applied("link: " + state_name(from) + " -> " + state_name(best) + " (loop closed; " + mm(best_d) +
                " from the circle's centre)",
            TransitionTaught{.from = state_name(from), .to = state_name(best), .input = input_name(in),
                             .update = UpdateKind::Relative, .transition = last_transition(spec_), .distance_m = best_d,
                             .circle_center = xyz(centre)});
  warn_new_restore_diagnostics(c, program_before);
}

void Programmer::branch_command(Ctx& c) {
  const Pose robot_now = robot_.current_pose();
  const PerceptionResult seen = perception_.perceive();
  Snapshot before = snapshot();
  // The object the operator means is the one the gripper points at: nearest the tool's approach
  // axis (apex at the TCP), and only within branch_max_angle of it, so a neighbour that the wide
  // camera also sees (e.g. the next cross) does not turn "nothing here" into a new input.
  int nearest = -1, partial = 0, ignored = 0;
  double nearest_angle = 0.0;
  const Eigen::Isometry3d tcp_inv = robot_now.X_world_tcp.inverse();
  for (int i = 0; i < static_cast<int>(seen.detections.size()); ++i) {
    const Detection& det = seen.detections[i];
    if (det.partial) {
      ++partial;
      continue;
    }
    const Eigen::Vector3d p_tcp = tcp_inv * det.X_world_object.translation();
    const double angle = std::acos(std::clamp(p_tcp.normalized().z(), -1.0, 1.0));
    if (angle > config_.branch_max_angle_rad) {
      ++ignored;
      continue;
    }
    if (nearest < 0 || angle < nearest_angle) nearest = i, nearest_angle = angle;
  }
  PendingBranch pb;
  bool reused = false;
  BranchTaken data{.state = state_name(current_), .detections = static_cast<int>(seen.detections.size()),
                   .ignored_off_axis = ignored};
  if (nearest < 0) {
    pb.input = Input::no_object();
  } else {
    const Detection& det = seen.detections[nearest];
    const Eigen::Vector3d p_world = det.X_world_object.translation();
    // In execution the camera perceives from where the state was reached (p_a): express the cone
    // for that camera pose, so a little guiding before BRANCH does not skew it.
    const Eigen::Isometry3d X_tcp_camera = robot_now.X_world_tcp.inverse() * seen.X_world_camera;
    const Eigen::Isometry3d X_world_camera_exec = p_prev_.X_world_tcp * X_tcp_camera;
    int sigma = -1;
    for (int s = 0; s < static_cast<int>(spec_.inputs.size()) && sigma < 0; ++s) {
      const BranchInput& b = spec_.inputs[s];
      if (b.conditions.size() == 1 && b.conditions[0].object_class == det.object_class &&
          in_region(b.conditions[0].region, X_world_camera_exec, p_world))
        sigma = s, reused = true;
    }
    if (sigma < 0) {
      std::string name = c.cmd.label.empty() ? config_.input_prefix + std::to_string(spec_.inputs.size() + 1) : c.cmd.label;
      for (const BranchInput& b : spec_.inputs)
        if (b.name == name) {
          c.refuse(feedback::kDuplicateName, "an input named \"" + name + "\" already exists");
          return;
        }
      const Eigen::Vector3d p_camera = X_world_camera_exec.inverse() * p_world;
      const double r = p_camera.norm();
      ConeRegion cone;
      cone.bearing_camera = p_camera / r;
      cone.half_angle = config_.cone_half_angle_rad;
      cone.range_min = config_.range_min_factor * r;
      cone.range_max = config_.range_max_factor * r;
      ObjectCondition cond;
      cond.object_class = det.object_class;
      cond.region = cone;
      cond.reference_yaw = yaw_of(det.X_world_object.linear());
      spec_.inputs.push_back({name, {cond}});
      sigma = static_cast<int>(spec_.inputs.size() - 1);
      data.range_m = r;
      data.bearing_camera = xyz(cone.bearing_camera);
    }
    pb.input = Input::branch(sigma);
    pb.object_class = det.object_class;
    const auto& ref = spec_.inputs[sigma].conditions.front().reference_yaw;
    pb.X_world_object = ref ? fold_object_yaw(det.X_world_object, det.symmetry_angle, *ref) : det.X_world_object;
    data.object_class = det.object_class;
    data.object_position = xyz(p_world);
  }
  const bool had_pending = pending_.has_value();
  pending_ = pb;
  data.input = input_name(pb.input);
  data.new_input = nearest >= 0 && !reused;
  undo_.push_back({CommandKind::Branch, std::move(before), robot_now, "branch on " + input_name(pb.input)});
  if (nearest < 0)
    c.applied("branch: nothing seen; the next transition requires s0 (no object found)", data);
  else
    c.applied("branch: seeing a " + pb.object_class + " object; the next transition requires " + input_name(pb.input) +
                  (reused ? " (known input)" : " (new input)"),
              data);
  if (had_pending) c.warn(feedback::kPendingDropped, "replaces the branch that was pending");
  if (partial > 0)
    c.warn(feedback::kPartialIgnored,
           std::to_string(partial) + " object(s) cut by the image border ignored (never matched by an input)");
  // Tell now what the next transition command will refuse.
  for (const Transition& t : spec_.transitions) {
    if (t.from != current_) continue;
    if (t.input == pb.input || t.input.kind == InputKind::Epsilon) {
      c.warn(feedback::kBranchWillConflict,
             "state " + state_name(current_) + " already has a transition for " + input_name(t.input) +
                 "; a transition for " + input_name(pb.input) + " here would make the program non-deterministic");
      break;
    }
  }
  warn_unrecorded_motion(c, p_prev_, current_, robot_now,
                         "in execution the camera perceives from the pose the state was reached with");
}

void Programmer::variable_command(Ctx& c) {
  Snapshot before = snapshot();
  const int n = spec_.variables;
  k_ = k_ >= n + 1 ? 1 : k_ + 1;
  undo_.push_back({CommandKind::Variable, std::move(before), robot_.current_pose(), "variable " + std::to_string(k_)});
  c.applied("variable: active pose variable " + std::to_string(k_) + (k_ > n ? " (new)" : " of " + std::to_string(n)),
            VariableSelected{.variable = k_, .variables = n});
}

void Programmer::undo_command(Ctx& c) {
  if (undo_.empty()) {
    c.refuse(feedback::kNothingToUndo, "there is nothing to undo");
    return;
  }
  UndoEntry e = std::move(undo_.back());
  undo_.pop_back();
  const StateId was = current_;
  const std::size_t states_before = spec_.states.size(), transitions_before = spec_.transitions.size();
  restore_snapshot(e.before);
  // Reverse what the robot did by itself; what the operator did by guiding stays as it is.
  bool robot_moved = false;
  if (e.kind == CommandKind::Gripper) {
    move_back(c, e.robot_before);
    robot_moved = true;
  } else if (e.kind == CommandKind::Restore &&
             !robot_.current_pose().X_world_tcp.isApprox(e.robot_before.X_world_tcp, 1e-12)) {
    // The reverse of the motion the restore itself just made.
    const MoveOutcome m = robot_.move_to(e.robot_before);
    robot_moved = true;
    if (m != MoveOutcome::Reached)
      c.warn(feedback::kMoveFailed, "the robot could not move back (" + std::string(to_string(m)) + ")");
  }
  c.applied("undo " + e.what + ": back in state " + state_name(current_),
            UndoDone{.undone = e.kind, .state = state_name(current_), .was = state_name(was),
                     .removed_states = static_cast<int>(states_before - spec_.states.size()),
                     .removed_transitions = static_cast<int>(transitions_before - spec_.transitions.size()),
                     .robot_moved = robot_moved});
}

MoveOutcome Programmer::move_back(Ctx& c, const Pose& target) {
  const Pose now = robot_.current_pose();
  const Eigen::Vector3d a = now.X_world_tcp.translation(), b = target.X_world_tcp.translation();
  const double h = config_.undo_clearance_m;
  // Over the clearance height unless not guided away sideways (within the unrecorded-motion
  // distance, e.g. still where the command was given, or straight above it). The last move is
  // the same single move to the state's pose with the tool as before (the robot port moves, then
  // toggles the tool there), so with h = 0 nothing changes.
  std::vector<Pose> vias;
  if (h > 0 && (a - b).head<2>().norm() > config_.unrecorded_motion_m) {
    const double z = std::max(a.z(), b.z()) + h;
    Pose up = now, across = target;
    up.X_world_tcp.translation().z() = z;
    across.X_world_tcp.translation().z() = z;
    across.tool = now.tool;  // what it holds stays held until it is back
    vias = {up, across};
  }
  static constexpr const char* kVia[] = {"up to the clearance height", "across at the clearance height"};
  for (std::size_t i = 0; i < vias.size(); ++i) {
    const MoveOutcome m = robot_.move_to(vias[i]);
    if (m == MoveOutcome::Reached) continue;
    if (m != MoveOutcome::Unreachable) {  // stopped on the way (a collision, a timeout): stay there
      c.warn(feedback::kMoveFailed, "the robot could not move back (" + std::string(to_string(m)) + ", " + kVia[i] + ")");
      return m;
    }
    c.warn(feedback::kMoveFailed, "the robot could not move back over the clearance height (unreachable); it moved back directly");
    break;
  }
  const MoveOutcome m = robot_.move_to(target);
  if (m != MoveOutcome::Reached)
    c.warn(feedback::kMoveFailed, "the robot could not move back (" + std::string(to_string(m)) + ")");
  return m;
}

void Programmer::run_command(Ctx& c) {
  Snapshot before = snapshot();
  if (pending_) {
    c.warn(feedback::kPendingDropped, "the pending branch (" + input_name(pending_->input) + ") is dropped");
    pending_.reset();
  }
  const Program program(spec_);
  ExecutionState exec = make_execution_state(program, robot_.current_pose());
  RunOptions options = config_.run;
  options.stop_when_stuck = true;
  RunResult r = run(program, exec, robot_, perception_, options);
  // Continue programming where the run ended; p_prev is p_a there (the pose the program
  // commanded), so relative moves taught next replay exactly.
  const StateId from = current_;
  if (program.valid_state(exec.state)) current_ = exec.state;
  p_prev_ = exec.pose;
  d_ = exec.variables;
  std::vector<RunStepNote> steps;
  for (const StepRecord& s : r.trace)
    steps.push_back({.t = s.t, .from = state_name(s.from), .to = state_name(s.to), .transition = s.transition,
                     .input = input_name(s.input), .update = s.update, .moved = s.moved, .outcome = s.outcome});
  undo_.push_back({CommandKind::Run, std::move(before), robot_.current_pose(), "run"});
  c.result.applied = true;
  c.add(FeedbackKind::Run, "run",
        "run: " + std::to_string(r.trace.size()) + " step(s), " + std::string(to_string(r.end)) + " (" + r.message +
            "); programming continues in state " + state_name(current_),
        RunFinished{.end = r.end, .message = r.message, .steps = std::move(steps), .state = state_name(current_),
                    .was = state_name(from)});
  if (r.end == RunEnd::ProgramError || r.end == RunEnd::MoveFailed || r.end == RunEnd::StepLimit ||
      r.end == RunEnd::TimeLimit || r.end == RunEnd::PhysicsFault)
    c.warn(feedback::kRunError, r.message, RunFailed{.end = r.end});
  c.result.run = std::move(r);
}

// ---------------------------------------------------------------------------------------------
// Loops rolled from two demonstrated iterations

void Programmer::note_transition(Ctx& c, ToolState tool_at_from) {
  const TransitionId t = static_cast<TransitionId>(spec_.transitions.size() - 1);
  if (!demo_.empty() && spec_.transitions[static_cast<std::size_t>(demo_.back().transition)].to !=
                            spec_.transitions[static_cast<std::size_t>(t)].from)
    demo_.clear();
  demo_.push_back({t, tool_at_from});
  loop_ = find_loop(Program(spec_), demonstrated(), config_.loop_roll);
  if (!loop_) return;
  std::vector<TransitionId> key = loop_->first;
  key.insert(key.end(), loop_->second.begin(), loop_->second.end());
  if (!offered_.insert(key).second) return;  // offered once per candidate
  const LoopCandidate& l = *loop_;
  const std::size_t k = static_cast<std::size_t>(l.k);
  LoopOffered offer{.k = l.k, .loop_start = state_name(l.loop_start()), .first_transitions = l.first,
                    .second_transitions = l.second};
  for (std::size_t i = 0; i <= k; ++i) offer.first_states.push_back(state_name(l.states[i]));
  for (std::size_t i = k; i <= 2 * k; ++i) offer.second_states.push_back(state_name(l.states[i]));
  for (std::size_t i = k + 1; i <= 2 * k; ++i) offer.removed_states.push_back(state_name(l.states[i]));
  auto span = [&](std::size_t from, std::size_t to) {
    return state_name(l.states[from]) + (to - from > 1 ? " -> ... -> " : " -> ") + state_name(l.states[to]);
  };
  c.add(FeedbackKind::Offer, feedback::kLoopDetected,
        "loop detected: " + span(k, 2 * k) + " repeats " + span(0, k) + " (" + std::to_string(l.k) +
            (l.k == 1 ? " transition" : " transitions") + "); press LOOP to roll it: " + state_name(l.first_end()) +
            " links back to " + state_name(l.loop_start()) + " and the second iteration's states go",
        std::move(offer));
}

void Programmer::roll_loop_command(Ctx& c) {
  // The candidate must still be what the program says (nothing since has changed the demonstration).
  const Program program_before(spec_);
  if (!loop_ || find_loop(program_before, demonstrated(), config_.loop_roll) != loop_) {
    c.refuse(feedback::kNoLoopCandidate,
             "no loop is detected: teach the loop body, then teach it once more the same way (the same commands "
             "with the same inputs and variables), then press LOOP");
    return;
  }
  Snapshot before = snapshot();
  const LoopCandidate l = *loop_;
  const std::size_t k = static_cast<std::size_t>(l.k);
  // The tool state where the first iteration ended, i.e. where the second began.
  const ToolState tool = demo_[demo_.size() - k].tool_at_from;
  std::vector<int> in_use;
  if (pending_ && pending_->input.kind == InputKind::Branch) in_use.push_back(pending_->input.sigma);
  std::vector<std::string> removed;
  for (std::size_t i = k + 1; i <= 2 * k; ++i) removed.push_back(state_name(l.states[i]));
  const std::string from = state_name(l.first_end()), to = state_name(l.loop_start()), was = state_name(current_);
  const std::size_t inputs_before = spec_.inputs.size();

  RolledLoop r = roll_loop(spec_, l, tool, in_use);
  spec_ = std::move(r.spec);
  // Programming continues at the loop's start, where a third iteration would begin; p_prev (the
  // pose the second iteration ended with) and d are what execution has there.
  current_ = r.state_map[static_cast<std::size_t>(l.loop_start())];
  if (pending_ && pending_->input.kind == InputKind::Branch)
    pending_->input.sigma = r.input_map[static_cast<std::size_t>(pending_->input.sigma)];
  demo_.clear();
  loop_.reset();
  offered_.clear();  // transition ids are reused from here on
  undo_.push_back({CommandKind::RollLoop, std::move(before), robot_.current_pose(),
                   "roll loop " + from + " -> " + to});
  c.applied("roll loop: " + from + " -> " + to + " (a loop of " + std::to_string(l.k) +
                (l.k == 1 ? " transition" : " transitions") + "; removed " + std::to_string(removed.size()) +
                " state(s) of the second iteration); programming continues in state " + to,
            LoopRolled{.from = from, .to = to, .k = l.k, .removed_states = removed,
                       .removed_inputs = static_cast<int>(inputs_before - spec_.inputs.size()), .transition = r.link,
                       .was = was, .update = UpdateKind::Relative});
  // A branch pending since the second iteration's end now belongs to the loop's start, which may
  // already have a transition for it (e.g. the body's own sigma): say so now, as BRANCH would.
  if (pending_)
    for (const Transition& t : spec_.transitions)
      if (t.from == current_ && (t.input == pending_->input || t.input.kind == InputKind::Epsilon)) {
        c.warn(feedback::kBranchWillConflict,
               "state " + state_name(current_) + " already has a transition for " + input_name(t.input) +
                   "; the pending branch (" + input_name(pending_->input) +
                   ") would make the next transition here non-deterministic");
        break;
      }
  warn_new_restore_diagnostics(c, program_before);
}

}  // namespace ersa
