#include "operator/diagnosis.hpp"

#include <algorithm>
#include <deque>
#include <limits>
#include <map>
#include <set>

namespace ersa::op {

const char* to_string(DiagnosisKind k) {
  switch (k) {
    case DiagnosisKind::Correct: return "correct";
    case DiagnosisKind::NextAction: return "next_action";
    case DiagnosisKind::MissingCase: return "missing_case";
    case DiagnosisKind::MissingSave: return "missing_save";
    case DiagnosisKind::WrongLink: return "wrong_link";
    case DiagnosisKind::MissingBranch: return "missing_branch";
    case DiagnosisKind::WrongCommand: return "wrong_command";
    case DiagnosisKind::Extra: return "extra";
  }
  return "?";
}

namespace {

// One transition the task needs, from the plan: taught from the state labelled `from`.
struct Expected {
  int c = 0, j = 0;          // plan case and step
  int branch_step = -1;      // the BRANCH step whose input it takes (-1: epsilon)
  Action action = Action::Guide;
  std::string from, label;   // label: the state it creates (Link: the target's label)
  InputKind input = InputKind::Epsilon;
  bool first_of_case = false;
};

std::vector<Expected> expected_transitions(const Plan& plan) {
  std::vector<Expected> out;
  for (int c = 0; c < int(plan.cases.size()); ++c) {
    const PlanCase& pc = plan.cases[c];
    std::string cur = pc.when_state.empty() ? "start" : pc.when_state;
    InputKind pending = InputKind::Epsilon;
    int branch_step = -1;
    bool first = true;
    for (int j = 0; j < int(pc.steps.size()); ++j) {
      const PlanStep& st = pc.steps[j];
      if (st.action == Action::Guide) continue;
      if (st.action == Action::Branch) {
        pending = st.expect == "s0" ? InputKind::NoObject : InputKind::Branch;
        branch_step = j;
        continue;
      }
      Expected e;
      e.c = c, e.j = j, e.action = st.action, e.from = cur, e.input = pending, e.branch_step = branch_step;
      e.first_of_case = first;
      first = false;
      if (st.action == Action::Link) {
        e.label = st.link_to;
        cur = st.link_to;
      } else {
        e.label = st.label.empty() ? pc.name + "#" + std::to_string(j) : st.label;
        cur = e.label;
      }
      pending = InputKind::Epsilon;
      branch_step = -1;
      out.push_back(e);
    }
  }
  return out;
}

const char* action_words(Action a) {
  switch (a) {
    case Action::AbsoluteMove: return "an absolute move (pin down)";
    case Action::RelativeMove: return "a relative move (pin up)";
    case Action::ObjectMove: return "an object-relative move (OBJECT)";
    case Action::Save: return "a save (twist clockwise)";
    case Action::Restore: return "a restore (twist counter-clockwise)";
    case Action::Gripper: return "the gripper (GRIPPER)";
    case Action::Link: return "a link (circle)";
    case Action::Branch: return "a branch (BRANCH)";
    case Action::Guide: return "guiding";
  }
  return "?";
}

const char* update_words(const Transition& t) {
  switch (t.update.kind) {
    case UpdateKind::Absolute: return "an absolute move";
    case UpdateKind::Relative: return t.update.is_identity_relative() ? "a link or gripper command" : "a relative move";
    case UpdateKind::RelativeToObject: return "an object-relative move";
    case UpdateKind::Save: return "a save";
    case UpdateKind::Restore: return "a restore";
  }
  return "?";
}

}  // namespace

Diagnosis diagnose(const DiagnosisInput& in, const Plan& plan) {
  const Program& p = *in.program;
  const auto& T = p.transitions();
  const int total = int(T.size());
  auto name = [&](StateId q) { return p.valid_state(q) ? p.states()[q].name : std::string("?"); };

  std::map<std::string, StateId> state_of;  // plan label -> program state
  std::set<StateId> mapped_states;
  state_of["start"] = p.initial_state();
  mapped_states.insert(p.initial_state());
  std::vector<bool> matched(T.size(), false);

  auto matches = [&](const Transition& t, const Expected& e) {
    if (t.input.kind != e.input) return false;
    const bool new_state = !mapped_states.count(t.to);
    switch (e.action) {
      case Action::AbsoluteMove: return t.update.kind == UpdateKind::Absolute && new_state;
      case Action::ObjectMove: return t.update.kind == UpdateKind::RelativeToObject && new_state;
      case Action::Save: return t.update.kind == UpdateKind::Save && new_state;
      case Action::Restore: return t.update.kind == UpdateKind::Restore && new_state;
      case Action::RelativeMove:
      case Action::Gripper: return t.update.kind == UpdateKind::Relative && new_state;
      case Action::Link: {
        const auto it = state_of.find(e.label);
        return t.update.kind == UpdateKind::Relative && it != state_of.end() && t.to == it->second;
      }
      default: return false;
    }
  };

  // The path of states from the initial state to q (breadth first over the program).
  auto path_to = [&](StateId q) {
    std::map<StateId, StateId> parent;
    std::deque<StateId> open{p.initial_state()};
    parent[p.initial_state()] = -1;
    while (!open.empty()) {
      const StateId s = open.front();
      open.pop_front();
      if (s == q) break;
      for (TransitionId t : p.transitions_from(s))
        if (!parent.count(T[t].to)) parent[T[t].to] = s, open.push_back(T[t].to);
    }
    std::vector<std::string> out;
    if (!parent.count(q)) return out;
    for (StateId s = q; s != -1; s = parent[s]) out.push_back(name(s));
    std::reverse(out.begin(), out.end());
    return out;
  };

  Diagnosis d;
  auto set_next = [&](const Expected& e) {
    d.plan_case = e.c;
    const bool redo_branch = e.branch_step >= 0 && !in.branch_pending;
    d.plan_step = redo_branch ? e.branch_step : e.j;
    d.action = redo_branch ? Action::Branch : e.action;
    d.step_label = redo_branch ? plan.cases[e.c].steps[e.branch_step].label : e.label;
    if (e.action == Action::Link && state_of.count(e.label)) d.link_to_state = name(state_of[e.label]);
  };
  auto undo_back = [&](int first_wrong, StateId back_to) {
    d.keep_transitions = first_wrong;
    d.undo_transitions = total - first_wrong;
    d.undo_to = name(back_to);
  };

  const std::vector<Expected> exp = expected_transitions(plan);
  for (const Expected& e : exp) {
    const auto from = state_of.find(e.from);
    if (from == state_of.end()) break;  // cannot happen for a well-formed plan (labels taught in order)
    const StateId q = from->second;
    int found = -1;
    std::vector<int> conflicts;
    for (TransitionId t : p.transitions_from(q)) {
      if (matched[t]) continue;
      if (found < 0 && matches(T[t], e)) found = t;
      else conflicts.push_back(t);
    }
    if (found >= 0) {
      matched[found] = true;
      if (e.action != Action::Link) {
        state_of[e.label] = T[found].to;
        mapped_states.insert(T[found].to);
      }
      continue;
    }
    set_next(e);
    d.at_state = name(q);
    const std::string case_name = plan.cases[e.c].name;
    if (conflicts.empty()) {
      // Nothing wrong at q. Anything taught that the task does not need (elsewhere)?
      int extra = std::numeric_limits<int>::max();
      for (int t = 0; t < total; ++t)
        if (!matched[t]) extra = std::min(extra, t);
      if (extra < total) {
        d.kind = DiagnosisKind::Extra;
        undo_back(extra, T[extra].from);
        d.message = "transition " + p.describe_transition(extra) + " is not part of the task: undo back to " + d.undo_to +
                    ", then continue at " + d.at_state + " with " + action_words(d.action);
        return d;
      }
      d.kind = e.first_of_case && e.c > 0 ? DiagnosisKind::MissingCase : DiagnosisKind::NextAction;
      if (d.kind == DiagnosisKind::MissingCase)
        d.message = "the case '" + case_name + "' is not taught yet: RUN until the program waits in " + d.at_state +
                    " with a " + plan.cases[e.c].sees + " object, then " + action_words(d.action);
      else
        d.message = std::string("so far so good; next: ") + action_words(d.action) + " in " + d.at_state;
      if (in.current_state != q) d.message += " (programming is now in " + name(in.current_state) + ")";
      return d;
    }
    const int first_wrong = *std::min_element(conflicts.begin(), conflicts.end());
    const Transition& w = T[first_wrong];
    undo_back(first_wrong, q);
    const std::string undo = d.undo_transitions > 0 ? "undo back to " + d.undo_to + " (" + std::to_string(d.undo_transitions) + " transition(s)), then " : std::string();
    if (e.input != InputKind::Epsilon && w.input.kind == InputKind::Epsilon) {
      d.kind = DiagnosisKind::MissingBranch;
      d.message = "the branch at " + d.at_state + " is missing (the program must look before it goes on): " + undo +
                  "press BRANCH there and teach " + action_words(e.action) + " again";
    } else if (e.action == Action::Save && w.update.kind != UpdateKind::Save) {
      d.kind = DiagnosisKind::MissingSave;
      d.path = path_to(q);
      std::string path;
      for (const auto& s : d.path) path += (path.empty() ? "" : " -> ") + s;
      d.message = "the pose variable is not saved on the path " + path + " before it is restored: " + undo + "save in " + d.at_state;
    } else if (e.action == Action::Link && w.update.kind == UpdateKind::Relative &&
               (mapped_states.count(w.to) || w.to <= w.from)) {
      d.kind = DiagnosisKind::WrongLink;
      d.wrong_state = name(w.to);
      d.message = "the link from " + d.at_state + " goes to " + d.wrong_state + ", it should go to " +
                  (d.link_to_state.empty() ? e.label : d.link_to_state) + ": " + undo + "circle over " +
                  (d.link_to_state.empty() ? e.label : d.link_to_state);
    } else {
      d.kind = DiagnosisKind::WrongCommand;
      d.wrong_state = update_words(w);
      d.message = std::string("in ") + d.at_state + " the task needs " + action_words(e.action) + ", not " + d.wrong_state +
                  ": " + undo + action_words(d.action);
    }
    return d;
  }
  // Every needed transition is there.
  int extra = std::numeric_limits<int>::max();
  for (int t = 0; t < total; ++t)
    if (!matched[t]) extra = std::min(extra, t);
  if (extra < total) {
    d.kind = DiagnosisKind::Extra;
    d.at_state = name(T[extra].from);
    undo_back(extra, T[extra].from);
    d.message = "the task is taught, but " + p.describe_transition(extra) + " is not needed: undo back to " + d.undo_to;
    return d;
  }
  d.kind = DiagnosisKind::Correct;
  d.keep_transitions = total;
  d.message = "the program has every case of the task";
  return d;
}

}  // namespace ersa::op
