#include "ersa/interpreter.hpp"

#include <algorithm>
#include <cmath>

namespace ersa {

std::string_view to_string(MoveOutcome m) {
  switch (m) {
    case MoveOutcome::Reached: return "reached";
    case MoveOutcome::Unreachable: return "unreachable";
    case MoveOutcome::Collision: return "collision";
    case MoveOutcome::Timeout: return "timeout";
  }
  return "?";
}

std::string_view to_string(RunEnd e) {
  switch (e) {
    case RunEnd::Final: return "final";
    case RunEnd::Idle: return "idle";
    case RunEnd::Stuck: return "stuck";
    case RunEnd::StepLimit: return "step_limit";
    case RunEnd::TimeLimit: return "time_limit";
    case RunEnd::ProgramError: return "program_error";
    case RunEnd::MoveFailed: return "move_failed";
    case RunEnd::PhysicsFault: return "physics_fault";
  }
  return "?";
}

bool needs_perception(const Program& program, StateId q) {
  for (TransitionId t : program.transitions_from(q))
    if (program.transitions()[t].input.kind != InputKind::Epsilon) return true;
  return false;
}

std::optional<int> match_input(const BranchInput& sigma, const PerceptionResult& perception) {
  if (sigma.conditions.empty()) return std::nullopt;
  std::vector<bool> used(perception.detections.size(), false);
  int first = -1;
  for (const ObjectCondition& c : sigma.conditions) {
    int best = -1;
    double best_score = 0.0;
    for (int i = 0; i < static_cast<int>(perception.detections.size()); ++i) {
      const Detection& det = perception.detections[i];
      if (used[i] || det.partial || det.object_class != c.object_class) continue;
      const Eigen::Vector3d p = det.X_world_object.translation();
      if (!in_region(c.region, perception.X_world_camera, p)) continue;
      const double score = region_score(c.region, perception.X_world_camera, p);
      if (best < 0 || score < best_score) best = i, best_score = score;
    }
    if (best < 0) return std::nullopt;
    used[best] = true;
    if (first < 0) first = best;
  }
  return first;
}

Eigen::Isometry3d fold_object_yaw(const Eigen::Isometry3d& X_world_object, double symmetry_angle,
                                  double reference_yaw) {
  const double yaw = yaw_of(X_world_object.linear());
  double delta = 0.0;
  if (symmetry_angle <= 0.0) {
    delta = wrap_angle(reference_yaw - yaw);
  } else if (symmetry_angle < 2.0 * M_PI - 1e-9) {
    delta = symmetry_angle * std::round(wrap_angle(reference_yaw - yaw) / symmetry_angle);
  }
  Eigen::Isometry3d X = X_world_object;
  X.linear() = Eigen::AngleAxisd(delta, Eigen::Vector3d::UnitZ()).toRotationMatrix() * X_world_object.linear();
  return X;
}

Selection select_transition(const Program& program, StateId q, const PerceptionResult* perception) {
  Selection sel;
  const auto& out = program.transitions_from(q);
  if (out.empty()) {
    sel.kind = Selection::Kind::Final;
    return sel;
  }
  const auto& transitions = program.transitions();
  for (TransitionId t : out) {
    if (transitions[t].input.kind == InputKind::Epsilon) {
      sel.kind = Selection::Kind::Fire;
      sel.transition = t;
      return sel;
    }
  }
  if (perception == nullptr) return sel;  // wait: cannot choose without perceiving

  // Sigma order, not file order: the input alphabet's order is the priority.
  std::vector<TransitionId> branches;
  for (TransitionId t : out)
    if (transitions[t].input.kind == InputKind::Branch) branches.push_back(t);
  std::stable_sort(branches.begin(), branches.end(),
                   [&](TransitionId a, TransitionId b) { return transitions[a].input.sigma < transitions[b].input.sigma; });
  for (TransitionId t : branches) {
    const int s = transitions[t].input.sigma;
    if (s < 0 || s >= static_cast<int>(program.inputs().size())) continue;
    const BranchInput& sigma = program.inputs()[s];
    if (auto det = match_input(sigma, *perception)) {
      const Detection& d = perception->detections[*det];
      sel.kind = Selection::Kind::Fire;
      sel.transition = t;
      sel.detection = *det;
      const auto& ref = sigma.conditions.front().reference_yaw;
      sel.X_world_object = ref ? fold_object_yaw(d.X_world_object, d.symmetry_angle, *ref) : d.X_world_object;
      return sel;
    }
  }
  for (TransitionId t : out) {
    if (transitions[t].input.kind == InputKind::NoObject) {
      sel.kind = Selection::Kind::Fire;
      sel.transition = t;
      return sel;
    }
  }
  return sel;  // wait
}

Expected<StepRecord> fire_transition(const Program& program, ExecutionState& state, const Selection& selection,
                                     RobotPort& robot) {
  const Transition& tr = program.transitions()[selection.transition];
  StepRecord rec;
  rec.t = robot.now();
  rec.from = state.state;
  rec.to = tr.to;
  rec.transition = selection.transition;
  rec.input = tr.input;
  rec.update = tr.update.kind;
  rec.X_world_object = selection.X_world_object;
  PoseVariables d = state.variables;
  auto target = apply_update(tr.update, state.pose, d, selection.X_world_object);
  if (!target) return make_error(program.describe_transition(selection.transition) + ": " + target.error().message);
  rec.target = *target;
  // An identity move with an unchanged tool (a link) and a save move nothing.
  const bool link = tr.update.is_identity_relative() && tr.update.p_bar.tool == state.pose.tool;
  rec.moved = tr.update.moves_robot() && !link;
  if (rec.moved) {
    rec.outcome = robot.move_to(rec.target);
    if (rec.outcome != MoveOutcome::Reached) return rec;  // state unchanged; caller ends the run
  }
  state.pose = rec.target;
  state.variables = std::move(d);
  state.state = tr.to;
  return rec;
}

RunResult run(const Program& program, ExecutionState& state, RobotPort& robot, PerceptionPort& perception,
              const RunOptions& options, const std::function<void(const StepRecord&)>& on_step) {
  RunResult result;
  const double t_start = robot.now();
  double wait_since = t_start;
  int steps = 0;
  for (;;) {
    if (std::string fault = robot.fault(); !fault.empty()) {
      result.end = RunEnd::PhysicsFault;
      result.message = std::move(fault);
      return result;
    }
    if (!program.valid_state(state.state)) {
      result.end = RunEnd::ProgramError;
      result.message = "current state #" + std::to_string(state.state) + " does not exist";
      return result;
    }
    if (robot.now() - t_start >= options.time_limit) {
      result.end = RunEnd::TimeLimit;
      result.message = "time limit of " + std::to_string(options.time_limit) + " s reached";
      return result;
    }
    if (steps >= options.max_steps) {
      result.end = RunEnd::StepLimit;
      result.message = "step limit of " + std::to_string(options.max_steps) + " reached";
      return result;
    }
    std::optional<PerceptionResult> seen;
    if (needs_perception(program, state.state)) seen = perception.perceive();
    const Selection sel = select_transition(program, state.state, seen ? &*seen : nullptr);
    if (sel.kind == Selection::Kind::Final) {
      result.end = RunEnd::Final;
      result.message = "reached final state " + program.states()[state.state].name;
      return result;
    }
    if (sel.kind == Selection::Kind::Wait) {
      if (options.stop_when_stuck) {
        result.end = RunEnd::Stuck;
        result.message = "no transition for what is seen in state " + program.states()[state.state].name;
        return result;
      }
      if (robot.now() - wait_since >= options.idle_timeout) {
        result.end = RunEnd::Idle;
        result.message = "idle in state " + program.states()[state.state].name;
        return result;
      }
      robot.wait(options.perceive_interval);
      continue;
    }
    auto rec = fire_transition(program, state, sel, robot);
    if (!rec) {
      result.end = RunEnd::ProgramError;
      result.message = rec.error().message;
      return result;
    }
    rec->step = steps++;
    result.trace.push_back(*rec);
    if (on_step) on_step(*rec);
    if (std::string fault = robot.fault(); !fault.empty()) {
      result.end = RunEnd::PhysicsFault;
      result.message = program.describe_transition(rec->transition) + ": " + fault;
      return result;
    }
    if (rec->moved && rec->outcome != MoveOutcome::Reached) {
      result.end = RunEnd::MoveFailed;
      result.message = program.describe_transition(rec->transition) + ": move " + std::string(to_string(rec->outcome));
      return result;
    }
    wait_since = robot.now();
  }
}

}  // namespace ersa
