// Questions to the researcher and what the participant does with the answer: rewinds, a case taught
// again, the test run after teaching and its repairs (teaching_session.hpp).
#include "operator/teaching_session.hpp"

#include <algorithm>
#include <cmath>


namespace ersa::op {

Diagnosis TeachingSession::ask_researcher(const std::string& why) {
  const Programmer& pr = cell_.session->programmer();
  const Diagnosis d = diagnose(pr.program(), pr.current_state(), pr.pending().has_value(), plan_);
  ++stats_.hints;
  ++stats_.hints_by_kind[to_string(d.kind)];
  annotate(cell_.world->time(), cell_.world->time(), "hint",
           {{"why", why}, {"kind", to_string(d.kind)}, {"answer", std::string(to_string(d.action))},
            {"case", d.plan_case >= 0 ? plan_.cases[d.plan_case].name : std::string()}, {"step", d.plan_step},
            {"label", d.step_label}, {"at", d.at_state}, {"undo_to", d.undo_to}, {"undo_transitions", d.undo_transitions},
            {"message", d.message}});
  return d;
}

bool TeachingSession::hint_confirms_step(const Diagnosis& d, const PlanCase& pc, int j) const {
  if (d.kind == DiagnosisKind::Correct || d.needs_undo() || d.plan_case != case_index_) return d.kind == DiagnosisKind::Correct;
  if (d.plan_step == j) return true;
  for (int k = d.plan_step; k >= 0 && k < j; ++k)
    if (pc.steps[k].action != Action::Branch && pc.steps[k].action != Action::Guide) return false;
  return d.plan_step >= 0 && d.plan_step < j;
}

std::string TeachingSession::label_of(const std::string& state) const {
  if (state == "start") return "start";
  for (const auto& [label, name] : labels_)
    if (name == state) return label;
  return {};
}

bool TeachingSession::rewind(const Diagnosis& first) {
  const Programmer& pr = cell_.session->programmer();
  Diagnosis d = first;
  for (int round = 0; round < 4 && d.needs_undo(); ++round) {
    for (int guard = 0; int(pr.spec().transitions.size()) > d.keep_transitions && guard < 400; ++guard)
      press(CommandKind::Undo, "repair: undo back to " + d.undo_to);
    d = diagnose(pr.program(), pr.current_state(), pr.pending().has_value(), plan_);
  }
  if (pr.pending() && d.action == Action::Branch) {
    press(CommandKind::Undo, "repair: branch again");
    d = diagnose(pr.program(), pr.current_state(), pr.pending().has_value(), plan_);
  }
  forget_undone_states();
  applied_.clear();
  branch_forgotten_ = false;
  pending_branch_ = pr.pending().has_value();
  if (d.kind == DiagnosisKind::Correct || d.needs_undo() || d.plan_case < 0) {
    stats_.notes.push_back("repair: nothing to re-teach (" + d.message + ")");
    return false;
  }
  resume_ = d;
  // The program now continues in at_state; teaching goes on there (a RUN first when the program
  // is elsewhere, e.g. a case that is not taught yet).
  const std::string label = label_of(d.at_state);
  current_label_ = label.empty() ? current_label_ : label;
  if (d.kind != DiagnosisKind::MissingCase && pr.current_state() < int(pr.spec().states.size()) &&
      pr.spec().states[pr.current_state()].name == d.at_state) {
    const auto p = places_.find(current_label_);
    const auto y = yaws_.find(current_label_);
    if (p != places_.end()) guide_back_to(p->second, y != yaws_.end() ? y->second : kHeading);
    resume_in_place_ = true;
  } else {
    resume_in_place_ = false;
  }
  stats_.notes.push_back("repair: " + d.message);
  return true;
}

void TeachingSession::reset_crosses() {
  for (const auto& marks : scenario().fixtures)
    if (marks.kind == world::FixtureKind::Marks) reset_marks(*cell_.world, marks, area(), stats_.notes);
}

bool TeachingSession::put_into_rectangle(const std::string& cls) {
  if (!cell_.world->cell().find_class(cls) || object_in_rectangle()) return false;
  const int id = put_into_area(*cell_.world, area(), cls, stats_.notes);
  cell_.task->arrivals().attend(*cell_.world, id);
  hands_off(0.5);  // it settles
  return object_in_rectangle().has_value();
}

bool TeachingSession::teach_from(int c, int j, bool resumed) {
  for (;;) {
    bool repair = false;
    for (int ci = c; ci < int(plan_.cases.size()); ++ci) {
      const CaseOutcome o = teach_case(ci, ci == c ? j : 0, ci == c && resumed);
      if (o == CaseOutcome::Failed) return false;
      if (o == CaseOutcome::Repair) {
        repair = true;
        break;
      }
    }
    if (!repair) return true;
    if (stats_.repairs >= prof_.recovery.max_repairs) {
      give_up("the researcher's hint needs a repair beyond the participant's limit (" + repair_.message + ")");
      return false;
    }
    ++stats_.repairs;
    if (!rewind(repair_)) return false;
    c = resume_.plan_case;
    j = resume_.plan_step;
    resumed = resume_in_place_;
  }
}

void TeachingSession::give_up(const std::string& why) {
  if (stats_.outcome == "completed") stats_.outcome = "gave_up";
  if (stats_.gave_up.empty()) stats_.gave_up = why;
  stats_.notes.push_back("gave up: " + why);
}

CaseOutcome TeachingSession::teach_case(int ci, int j0, bool resumed) {
  const PlanCase& pc = plan_.cases[ci];
  case_index_ = ci;
  if (resumed) {
    if (const auto it = case_object_.find(ci); it != case_object_.end()) object_ = it->second.first, object_yaw_ = it->second.second;
  } else {
    if (taught_.count(ci)) reset_crosses();
    if (pc.when_state != "start") {
      // Run until the program is stuck in the situation this case teaches.
      bool found = false;
      for (int r = 0; r < 8 && !found && cell_.world->time() < plan_.max_session_time_s; ++r) {
        if (!wait_for_object(30.0) && !(clear_rectangle_edge() && wait_for_object(30.0)) && !put_into_rectangle(pc.sees)) break;
        inbox_.clear();
        press(CommandKind::Run, "run until stuck");
        const auto obj = object_in_rectangle();
        const std::string state = cell_.session->programmer().spec().states[cell_.session->programmer().current_state()].name;
        const bool at_case_state = labels_.count(pc.when_state) && labels_[pc.when_state] == state;
        found = obj && obj->cls == pc.sees && at_case_state;
        // Stuck where the case begins, but with an object of another class: one the program has no
        // branch for yet (an arrival order other than the plan's), or a leftover the camera does not
        // report (left on the rectangle's border by an earlier regrasp). Running again would see
        // the same; the researcher takes it away and the attendant brings the next.
        if (!found && obj && at_case_state) take_away_from_rectangle(pc.sees);
      }
      if (!found) {
        stats_.notes.push_back("never stuck at " + pc.when_state + " with a " + pc.sees + " object");
        // Lost: ask the researcher; an earlier error to undo is a repair, anything else the end.
        if (cell_.world->time() < plan_.max_session_time_s) {
          repair_ = ask_researcher("the program never stops at " + pc.when_state + " with a " + pc.sees + " object");
          if (repair_.needs_undo() || (repair_.plan_case >= 0 && repair_.plan_case < ci)) return CaseOutcome::Repair;
        }
        give_up("never stuck at " + pc.when_state + " with a " + pc.sees + " object");
        return CaseOutcome::Failed;
      }
      current_label_ = pc.when_state;
      yaw_ = kHeading;
    } else if (!pc.sees.empty()) {
      // The case is taught with an object of its class, whatever the attendant brought first.
      for (int r = 0; r < 8 && cell_.world->time() < plan_.max_session_time_s; ++r) {
        if (!wait_for_object(30.0) && !put_into_rectangle(pc.sees)) break;
        if (const auto o = object_in_rectangle(); o && o->cls == pc.sees) break;
        take_away_from_rectangle(pc.sees);
      }
    }
    if (auto o = object_in_rectangle()) {
      object_ = o->X;
      object_yaw_ = folded_yaw(*o);
    }
    case_object_[ci] = {object_, object_yaw_};
    taught_.insert(ci);
    j0 = 0;
  }
  case_first_applied_step_ = 0;
  if (!resumed && shift_case_ == ci) shift_case_ = -1, cross_shift_ = 0;
  // A repaired step is done right, and so are the steps before it that a lost grasp makes the
  // participant teach again.
  int right_through = resumed ? j0 : -1;
  if (resumed) regrasp_if_lost(pc, j0);
  for (int j = j0; j < int(pc.steps.size());) {
    const bool allow_errors = j > right_through;
    if (cell_.world->time() > plan_.max_session_time_s) {
      stats_.notes.push_back("session time limit");
      stats_.outcome = "time_limit";
      return CaseOutcome::Failed;
    }
    const StepOutcome o = do_step(pc, j, allow_errors);
    if (o == StepOutcome::GaveUp) {
      give_up("step " + pc.steps[j].label + " (" + to_string(pc.steps[j].action) + ") after " +
              std::to_string(prof_.recovery.max_attempts) + " attempts");
      return CaseOutcome::Failed;
    }
    if (o == StepOutcome::Repair) return CaseOutcome::Repair;
    if (o == StepOutcome::Rewind) {
      int k = rewind_to_save(pc);
      if (k < 0) return CaseOutcome::Failed;
      right_through = k;  // now remembers the save
      regrasp_if_lost(pc, k);
      j = k;
      continue;
    }
    ++j;
  }
  applied_.clear();
  if (shift_case_ == ci) clear_demonstration_crosses();  // the researcher takes the demonstration's cubes away
  return CaseOutcome::Done;
}

std::string TeachingSession::final_test_run() {
  if (!wait_for_object(30.0)) {
    stats_.notes.push_back("no object arrived for a test run (the arrival schedule is used up)");
    return {};
  }
  // The researcher clears the marks first, as before a case is taught again: a test cube must
  // not be placed onto one of the demonstration's or an earlier test run's.
  const std::size_t notes_before = stats_.notes.size();
  reset_crosses();
  if (stats_.notes.size() != notes_before) {
    stats_.notes.push_back("the researcher reset the marks for test run " + std::to_string(stats_.test_runs + 1));
    hands_off(0.5);  // what was put back settles
  }
  inbox_.clear();
  ++stats_.test_runs;
  press(CommandKind::Run, "test run after teaching");
  const FeedbackEvent* r = find(inbox_, FeedbackKind::Run);
  const RunFinished* run = r ? r->get<RunFinished>() : nullptr;
  if (run) stats_.final_run_end = std::string(to_string(run->end));
  last_run_state_ = run ? run->state : std::string();
  if (const auto* w = find(inbox_, FeedbackKind::Warning, feedback::kRunError)) {
    stats_.notes.push_back("test run failed: " + w->message);
    return w->message.empty() ? std::string("run error") : w->message;
  }
  return {};
}

bool TeachingSession::self_diagnose(const std::string& message, Diagnosis& d) const {
  if (message.find("restore of pose variable") == std::string::npos || message.find("not set") == std::string::npos) return false;
  const std::string label = label_of(last_run_state_);
  for (int c = 0; c < int(plan_.cases.size()); ++c) {
    const auto& steps = plan_.cases[c].steps;
    int at = -1;
    for (int k = 0; k < int(steps.size()); ++k)
      if (steps[k].label == label) at = k;
    if (at < 0) continue;
    int save = -1;
    for (int k = 0; k < int(steps.size()); ++k)
      if (steps[k].action == Action::Save && (k <= at + 1)) save = k;
    if (save <= 0) return false;
    std::string before = c == 0 ? "start" : plan_.cases[c].when_state;
    for (int k = 0; k < save; ++k)
      if (!steps[k].label.empty() && steps[k].action != Action::Branch && steps[k].action != Action::Guide) before = steps[k].label;
    const auto it = labels_.find(before);
    if (it == labels_.end()) return false;
    const Program p = cell_.session->programmer().program();
    const auto q = p.find_state(it->second);
    if (!q) return false;
    int keep = int(p.transitions().size());
    for (TransitionId t : p.transitions_from(*q)) keep = std::min(keep, t);
    d = Diagnosis{};
    d.kind = DiagnosisKind::MissingSave;
    d.plan_case = c, d.plan_step = save, d.action = Action::Save, d.step_label = steps[save].label;
    d.at_state = d.undo_to = it->second;
    d.keep_transitions = keep;
    d.undo_transitions = int(p.transitions().size()) - keep;
    d.message = "(the participant's own reading of the failed run) the save after " + before + " is missing: undo back to " + it->second;
    return true;
  }
  return false;
}

void TeachingSession::test_and_repair() {
  for (;;) {
    const std::string failure = final_test_run();
    if (failure.empty()) return;
    if (!notices(prof_.recovery.failed_run())) {
      ++stats_.unnoticed["failed_run"];
      return;
    }
    if (stats_.repairs >= prof_.recovery.max_repairs) {
      give_up("the test run still fails after " + std::to_string(stats_.repairs) + " repair(s): " + failure);
      return;
    }
    Diagnosis d;
    if (!self_diagnose(failure, d)) {
      d = ask_researcher("the test run failed: " + failure);
      if (d.kind == DiagnosisKind::Correct) {
        // The program is the task's: what failed was the cell's test (a move that timed out, the
        // arrival area blocked, no object left). The researcher says so and the
        // session ends as completed; the scored run after the session decides the program.
        stats_.notes.push_back("the researcher: the program is right, the test run failed outside it (" + failure + ")");
        return;
      }
    }
    ++stats_.repairs;
    if (!rewind(d)) return;
    if (!teach_from(resume_.plan_case, resume_.plan_step, resume_in_place_)) {
      stats_.finished = false;
      return;
    }
  }
}

}  // namespace ersa::op
