// One plan step as the participant makes it, with the profile's errors and their noticing; loops
// demonstrated twice; an object lost from the gripper regrasped (teaching_session.hpp).
#include "operator/teaching_session.hpp"

#include <algorithm>
#include <cmath>


namespace ersa::op {

StepOutcome TeachingSession::do_step(const PlanCase& pc, int j, bool allow_errors) {
  const PlanStep& st = pc.steps[j];
  // A question before the step. The answer confirms it (then no error is injected into it; the
  // error draws still consume their numbers, so participants stay comparable across ask rates)
  // or points at an earlier error, which is repaired first.
  bool asked = false;
  if (st.action == Action::Link && prof_.loops == LoopStrategy::DemonstrateTwice && !st.demonstrate.empty() && !linking_instead_)
    return demonstrate_loop(pc, j, allow_errors);
  // No questions inside a demonstration: the participant repeats what it just did.
  if (!in_demonstration_ && st.action != Action::Guide && prof_.recovery.ask_probability > 0 &&
      ask_rng_.chance(prof_.recovery.ask_probability)) {
    asked = true;
    const Diagnosis d = ask_researcher("question before step " + (st.label.empty() ? std::string(to_string(st.action)) : st.label));
    if (!hint_confirms_step(d, pc, j)) {
      repair_ = d;
      return StepOutcome::Repair;
    }
  }
  const double error_gate = asked ? 0.0 : 1.0;
  if (st.action == Action::Save && allow_errors && draw_error("forgot_save", error_gate * prof_.errors.forgot_save)) return StepOutcome::Done;
  if (st.action == Action::Branch && allow_errors && draw_error("forgot_branch", error_gate * prof_.errors.forgot_branch)) {
    branch_forgotten_ = true;
    forgotten_branch_place_ = cell_.world->X_world_tcp().translation();  // where it should have been pressed
    return StepOutcome::Done;
  }
  int failures = 0;
  bool hinted = false;
  for (int attempt = 0; attempt < prof_.recovery.max_attempts; ++attempt) {
    if (failures >= prof_.recovery.hint_after_failures && !hinted && !in_demonstration_) {
      hinted = true;
      const Diagnosis d = ask_researcher("step " + (st.label.empty() ? std::string(to_string(st.action)) : st.label) + " failed " +
                                         std::to_string(failures) + " time(s)");
      if (!hint_confirms_step(d, pc, j)) {
        repair_ = d;
        return StepOutcome::Repair;
      }
    }
    const bool errors_ok = allow_errors && !hinted;
    // Where to do it.
    Eigen::Vector3d circle_center = Eigen::Vector3d::Zero();
    if (st.action == Action::Link) {
      const auto it = places_.find(st.link_to);
      Eigen::Vector3d target = it != places_.end() ? it->second : cell_.world->X_world_tcp().translation();
      if (errors_ok && attempt == 0 && draw_error("wrong_link", error_gate * prof_.errors.wrong_link)) {
        // The circle over another state's place (one the participant confuses with it).
        for (const auto& [lab, p] : places_)
          if ((p - target).norm() > 0.05 && lab != current_label_) {
            target = p;
            if (rng_.chance(0.5)) break;
          }
      }
      circle_center = target;
      guide_to(target + Eigen::Vector3d(0, 0, plan_.link_circle_height), kHeading);
    } else if (st.at) {
      double yaw = kHeading;
      if (st.align_object) yaw = kHeading + object_yaw_;
      else if (st.action == Action::RelativeMove || st.action == Action::Guide || st.action == Action::Gripper) yaw = yaw_;
      PlaceRef place = *st.at;
      // After a rolled loop the case goes on where the second iteration ended: one loop step on.
      if (place.mark >= 0 && !in_demonstration_ && case_index_ == shift_case_ && j > shift_after_step_)
        place.mark = std::clamp(place.mark + cross_shift_, 0, int(scenario().fixture(place.fixture).positions.size()) - 1);
      // After a hint on a dip that kept missing, the researcher points at the container's middle.
      if (hinted && is_dip(place)) place.xyz.x() = place.xyz.y() = 0.0;
      guide_to(resolve(place), yaw);
    }
    if (st.action == Action::Guide) return StepOutcome::Done;
    if (st.action == Action::Branch) {
      // Over the arrival rectangle: wait until an object has arrived (the participant sees it).
      const auto& rc = area();
      const Eigen::Vector3d p = cell_.world->X_world_tcp().translation();
      const bool over_rectangle = std::hypot(p.x() - rc.center[0], p.y() - rc.center[1]) < 0.15;
      if (st.expect == "new_input" && over_rectangle && !wait_for_object(30.0))
        stats_.notes.push_back("no object arrived for " + st.label);
    }
    // Do it.
    inbox_.clear();
    const Eigen::Vector3d p_arm = cell_.world->X_world_tcp().translation();
    bool botch = false;
    if (auto g = gesture_for(st.action)) {
      if (errors_ok) botch = draw_error("botched_gesture", error_gate * prof_.errors.botched_gesture);
      // A botched interface gesture may look like the paper gesture it resembles (counted apart).
      bool confuse = false;
      if (botch && is_interface_gesture(*g) && look_alike(*g) != GestureKind::Guiding && rng_.chance(prof_.gestures.confusion_share)) {
        confuse = true;
        --stats_.errors["botched_gesture"];
        ++stats_.errors["confused_gesture"];
      }
      gesture(*g, circle_center, botch, st.label, confuse);
    } else if (st.action == Action::ObjectMove) {
      press(CommandKind::ObjectRelativeMove, st.label);
    } else if (st.action == Action::Gripper) {
      press(CommandKind::Gripper, st.label);
    } else if (st.action == Action::Branch) {
      press(CommandKind::Branch, st.label);
    }
    // Judge what was heard against the intent.
    const std::optional<CommandKind> meant = command_of(st.action);
    const FeedbackEvent* applied = nullptr;
    const FeedbackEvent* other = nullptr;
    for (const auto& e : inbox_)
      if (e.kind == FeedbackKind::Applied) (e.command() == meant ? applied : other) = &e;
    const FeedbackEvent* refused = find(inbox_, FeedbackKind::Refused);
    if (other && !applied) {  // something else was applied (a gesture taken for another)
      ++failures;
      if (notices()) undo("feedback: " + other->message);
      else ++stats_.unnoticed["wrong_command"];
      continue;
    }
    if (!applied && st.action == Action::Link && refused && !notices(prof_.recovery.refused_link())) {
      // Believes the loop closed: goes on as if it had been.
      ++stats_.unnoticed["refused_link"];
      current_label_ = st.link_to;
      return StepOutcome::Done;
    }
    if (!applied) {
      ++failures;
      // The refusal says what is missing (no branch with an object; an epsilon beside an input or
      // a second epsilon where the meant branch would have given a new input): press BRANCH.
      // Not when the step was the branch itself: then its gesture was taken for a move (a tap
      // twice made as one tap), which the participant heard, and it is simply made again.
      if (refused && st.action != Action::Branch &&
          (branch_forgotten_ || refused->code == feedback::kNoObjectBranch || refused->code == feedback::kEpsilonBesideInput))
        repair_forgotten_branch();
      continue;  // not recognized / refused: try again
    }
    // Applied: is it what was meant?
    if (st.action == Action::Branch) {
      const std::string in = input_of(*applied);
      pending_branch_ = true;
      if (st.expect == "s0" && in != "s0") stats_.notes.push_back("branch at " + current_label_ + " saw an object (" + in + ")");
      applied_.push_back({j, p_arm, yaw_});
      return StepOutcome::Done;
    }
    bool wrong = false, wrong_input = false;
    std::string why;
    const std::string input = input_of(*applied);
    // The participant meant a branch before this step (pressed or forgotten): the transition
    // should carry its input, not epsilon.
    const bool want_input = pending_branch_ || branch_forgotten_;
    if (!input.empty() && want_input != (input != "epsilon")) wrong = wrong_input = true, why = "input " + input;
    if (st.action == Action::Link) {
      const auto it = labels_.find(st.link_to);
      if (it != labels_.end() && reached_of(*applied) != it->second) wrong = true, why = "linked to " + reached_of(*applied);
    }
    if (wrong) {
      ++failures;
      if (notices(wrong_input ? prof_.recovery.notice_probability : prof_.recovery.wrong_state())) {
        undo("feedback contradicts the intent: " + why);
        if (branch_forgotten_) repair_forgotten_branch();
        continue;
      }
      ++stats_.unnoticed[wrong_input ? "forgot_branch" : "wrong_link"];
    }
    // A dip into the container: the participant sees (wrist image, the object against the rim)
    // whether the held object went in deep enough, and notices a miss with its probability.
    if (!wrong && st.at && is_dip(*st.at) && dip_missed(*dip_into(*st.at))) {
      ++failures;
      ++stats_.errors["missed_dip"];
      if (notices()) {
        undo("saw the object miss the container");
        // Out again, clear of the rim, before trying once more.
        Eigen::Vector3d up = cell_.world->X_world_tcp().translation();
        up.z() = std::max(up.z(), dip_into(*st.at)->rim_height + 0.15);
        guide_to(up, yaw_);
        continue;
      }
      ++stats_.unnoticed["missed_dip"];
    }
    pending_branch_ = false;
    branch_forgotten_ = false;
    if (st.action != Action::Link && !st.label.empty()) {
      labels_[st.label] = reached_of(*applied);
      places_[st.label] = st.action == Action::Restore ? cell_.world->X_world_tcp().translation() : p_arm;
      yaws_[st.label] = yaw_;
      current_label_ = st.label;
    } else if (st.action == Action::Link) {
      current_label_ = st.link_to;
    }
    applied_.push_back({j, p_arm, yaw_});
    // A restore of a variable never saved: the warning says so.
    if (st.action == Action::Restore && (find(inbox_, FeedbackKind::Warning, feedback::kRestoreNotSaved) ||
                                         find(inbox_, FeedbackKind::Warning, feedback::kVariableNotSet))) {
      if (notices(prof_.recovery.restore_warning())) {
        undo("warning: restore before save");
        return StepOutcome::Rewind;
      }
      ++stats_.unnoticed["forgot_save"];
    }
    return StepOutcome::Done;
  }
  stats_.notes.push_back("gave up on step " + st.label + " (" + to_string(st.action) + ")");
  return StepOutcome::GaveUp;
}

StepOutcome TeachingSession::demonstrate_loop(const PlanCase& pc, int j, bool allow_errors) {
  const PlanStep& link = pc.steps[j];
  PlanCase demo{pc.name, pc.when_state, pc.sees, link.demonstrate};
  for (int attempt = 0; attempt < kDemonstrations; ++attempt) {
    occupy_demonstration_crosses();
    const std::size_t before = applied_.size();
    const std::string label_before = current_label_;
    in_demonstration_ = true;
    StepOutcome o = StepOutcome::Done;
    for (int k = 0; k < int(demo.steps.size()) && o == StepOutcome::Done; ++k) o = do_step(demo, k, allow_errors);
    in_demonstration_ = false;
    for (std::size_t a = before; a < applied_.size(); ++a) applied_[a].step = j;  // all belong to the link's step
    if (o == StepOutcome::Done) {
      inbox_.clear();
      press(CommandKind::RollLoop, "roll the demonstrated loop");
      if (find_applied(inbox_, CommandKind::RollLoop)) {
        applied_.resize(before);  // the roll took the second iteration's changes: one UNDO takes it back
        applied_.push_back({j, cell_.world->X_world_tcp().translation(), yaw_});
        // The program continues where the second iteration ended (p_prev): the rest of the case
        // is taught there, its cross places one loop step on (the crosses of the demonstration
        // stay occupied until the case is taught).
        shift_case_ = case_index_;
        shift_after_step_ = j;
        cross_shift_ = demonstration_cross_shift(pc, j);
        current_label_ = link.link_to;
        pending_branch_ = branch_forgotten_ = false;
        stats_.notes.push_back("loop rolled from two demonstrated iterations (back to " + link.link_to + ")");
        return StepOutcome::Done;
      }
      const FeedbackEvent* refused = find(inbox_, FeedbackKind::Refused);
      stats_.notes.push_back("LOOP refused after the demonstration: " + (refused ? refused->message : std::string("no answer")));
    }
    // Take the demonstration back and make it again from where the first iteration ended.
    while (applied_.size() > before) undo("the demonstration was not taken as a loop");
    current_label_ = label_before;
    pending_branch_ = cell_.session->programmer().pending().has_value();
    branch_forgotten_ = false;
    if (const auto p = places_.find(current_label_); p != places_.end())
      guide_to(p->second, yaws_.count(current_label_) ? yaws_[current_label_] : kHeading);
  }
  clear_demonstration_crosses();
  stats_.notes.push_back("links the loop to " + link.link_to + " instead of demonstrating it");
  linking_instead_ = true;
  const StepOutcome o = do_step(pc, j, allow_errors);
  linking_instead_ = false;
  return o;
}

int TeachingSession::demonstration_cross_shift(const PlanCase& pc, int j) {
  int first = -1, second = -1;
  for (int k = 0; k < j; ++k)
    if (pc.steps[k].at && pc.steps[k].at->mark >= 0) first = pc.steps[k].at->mark;
  for (const auto& d : pc.steps[j].demonstrate)
    if (d.at && d.at->mark >= 0) second = d.at->mark;
  return first >= 0 && second >= 0 ? second - first : 0;
}

void TeachingSession::regrasp_if_lost(const PlanCase& pc, int& j) {
  // The plan's GRIPPER steps toggle, from open at the case's start: after an odd number the
  // state holds the case's object.
  int grasp = -1, grippers = 0;
  for (int k = 0; k < j && k < int(pc.steps.size()); ++k)
    if (pc.steps[k].action == Action::Gripper) grasp = k, ++grippers;
  if (grippers % 2 == 0 || pc.sees.empty()) return;
  const int held = cell_.world->held_object();
  const auto held_state = held >= 0 ? cell_.world->object(held) : std::nullopt;
  if (held_state && held_state->class_name == pc.sees) return;
  const std::string lost = held_state ? "a " + held_state->class_name + " object instead of a " + pc.sees + " object" : "nothing";
  const auto it = case_object_.find(case_index_);
  if (it == case_object_.end()) {
    stats_.notes.push_back("resumed with the gripper holding " + lost + "; the case's object is not known");
    return;
  }
  // The state the grasp was taught in: undo until the program is back there.
  std::string before = pc.when_state;
  for (int k = 0; k < grasp; ++k)
    if (!pc.steps[k].label.empty() && pc.steps[k].action != Action::Branch && pc.steps[k].action != Action::Guide) before = pc.steps[k].label;
  const auto target = labels_.find(before);
  if (target == labels_.end()) {
    stats_.notes.push_back("resumed with the gripper holding " + lost + "; the state before the grasp (" + before + ") is not known");
    return;
  }
  const Programmer& pr = cell_.session->programmer();
  const auto state_name = [&] { return pr.spec().states[std::size_t(pr.current_state())].name; };
  for (int guard = 0; state_name() != target->second && pr.undo_depth() > 0 && guard < 2 * int(pc.steps.size()); ++guard)
    undo("the gripper holds " + lost + ": undo back to before the grasp");
  forget_undone_states();
  applied_.clear();
  if (state_name() != target->second) {
    stats_.notes.push_back("resumed with the gripper holding " + lost + " and the grasp could not be undone");
    return;
  }
  // The researcher: the gripper opened where an undo's move failed (a failed move leaves the
  // tool as it is), the lost object away, and -- once the participant has guided the open
  // gripper back to where the grasp was taught -- a fresh one where the case's object lay.
  if (cell_.world->tool_state() == ToolState::Closed) {
    cell_.world->set_gripper(ToolState::Open);
    stats_.notes.push_back("the researcher opened the gripper (the undo of the grasp could not move back)");
    hands_off(0.5);  // what it held drops
  }
  if (last_held_ >= 0 && cell_.world->object(last_held_) && cell_.world->held_object() != last_held_) cell_.world->remove_object(last_held_);
  // What the gripper held instead of the case's object goes too: let go, it may rest on another
  // object (the fingers no longer hold it) and drop onto the case's place once that one is gone.
  if (held >= 0 && cell_.world->object(held) && cell_.world->held_object() != held) cell_.world->remove_object(held);
  // The case's place is cleared as a column, whatever lies above it falls into it.
  const Eigen::Vector3d p_case = it->second.first.translation();
  for (const auto& o : cell_.world->objects())
    if ((o.X_world_object.translation() - p_case).head<2>().norm() < kRegraspClearRadius_m) cell_.world->remove_object(o.id);
  current_label_ = before;
  if (const auto y = yaws_.find(current_label_); y != yaws_.end()) yaw_ = y->second;
  if (const auto p = places_.find(current_label_); p != places_.end()) guide_back_to(p->second, yaw_);
  const int id = cell_.world->spawn_object(pc.sees, it->second.first);
  cell_.task->arrivals().attend(*cell_.world, id);  // its place in the rectangle stays reserved while it is carried
  hands_off(0.3);  // the new object settles between the open fingers
  stats_.notes.push_back("the gripper held " + lost + ": undid the grasp, the researcher put a " + pc.sees +
                         " object back (" + std::to_string(id) + "), teaching again from " + pc.steps[grasp].label);
  object_ = it->second.first;
  object_yaw_ = it->second.second;
  j = grasp;
}

void TeachingSession::forget_undone_states() {
  std::set<std::string> names;
  for (const auto& st : cell_.session->programmer().spec().states) names.insert(st.name);
  for (auto it = labels_.begin(); it != labels_.end();) it = names.count(it->second) ? std::next(it) : labels_.erase(it);
}

int TeachingSession::rewind_to_save(const PlanCase& pc) {
  int save = -1;
  for (int k = 0; k < int(pc.steps.size()); ++k)
    if (pc.steps[k].action == Action::Save) save = k;
  if (save < 0) return -1;
  while (!applied_.empty() && applied_.back().step > save && applied_.back().step >= case_first_applied_step_) undo("rewind to the forgotten save");
  if (!applied_.empty()) guide_back_to(applied_.back().p_arm, applied_.back().yaw);
  return save;
}

}  // namespace ersa::op
