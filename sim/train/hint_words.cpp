#include "train/hint_words.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "operator/plan_places.hpp"

namespace ersa::train {
namespace {

// "24 cm", "0.5 cm": centimetres, one decimal when it matters.
std::string cm(double m) {
  char b[32];
  const double v = std::round(m * 1000.0) / 10.0;
  if (std::abs(v - std::round(v)) < 1e-9) std::snprintf(b, sizeof b, "%.0f cm", v);
  else std::snprintf(b, sizeof b, "%.1f cm", v);
  return b;
}

std::string ordinal(int k) {
  static const char* const words[] = {"first", "second", "third", "fourth", "fifth", "sixth", "seventh", "eighth"};
  if (k >= 0 && k < 8) return words[k];
  return std::to_string(k + 1) + "th";
}

const world::ObjectClassConfig* find_class(const task::Scenario& s, const std::string& name) {
  for (const auto& c : s.object_classes)
    if (c.name == name) return &c;
  return nullptr;
}

std::string object_word(const world::ObjectClassConfig* c) {
  if (!c) return "object";
  if (c->shape == ObjectShape::Cylinder) return "cylinder";
  const auto& z = c->size;
  if (z.size() >= 3 && std::abs(z[0] - z[1]) < 1e-6 && std::abs(z[1] - z[2]) < 1e-6) return "cube";
  return "box";
}

double half_height(const world::ObjectClassConfig* c) {
  if (!c || c->size.empty()) return 0.0;
  if (c->shape == ObjectShape::Cylinder) return c->size.size() >= 2 ? 0.5 * c->size[1] : 0.0;
  return c->size.size() >= 3 ? 0.5 * c->size[2] : 0.5 * c->size[0];
}

// A fixture in words: its scenario name with spaces ("bath a"); the area objects arrive in is
// "the arrival ..." unless its name says so.
std::string fixture_words(const world::FixtureConfig& f, const task::Scenario& s) {
  std::string w = f.name;
  for (char& c : w)
    if (c == '_' || c == '-') c = ' ';
  if (f.kind == world::FixtureKind::Area && f.name == s.arrivals.area && w.find("arrival") == std::string::npos) w = "arrival " + w;
  return w;
}

// Mark k of a marks fixture as a person sees the row on the page (its default view looks along
// -x, so +y is to the right): "the second cross from the right" when the row runs along y, else
// "cross 2 of the NAME".
std::string mark_words(const world::FixtureConfig& f, int k, const task::Scenario& s) {
  if (f.positions.size() >= 2 && k >= 0) {
    const Eigen::Vector2d d = world::mark_xy(f, f.positions.size() - 1) - world::mark_xy(f, 0);
    if (std::abs(d.y()) > 2.0 * std::abs(d.x())) return "the " + ordinal(k) + " cross from the " + (d.y() < 0 ? "right" : "left");
  }
  return "cross " + std::to_string(k + 1) + " of the " + fixture_words(f, s);
}

// How a step is made on the page.
std::string how(op::Action a, const std::string& expect) {
  switch (a) {
    case op::Action::AbsoluteMove: return "pin down (an absolute move: Shift-drag the gripper about 3 cm down and back, then hold still)";
    case op::Action::RelativeMove: return "pin up (a relative move: Shift-drag the gripper about 3 cm up and back, then hold still)";
    case op::Action::ObjectMove: return "press OBJECT (key 1; an object-relative move)";
    case op::Action::Save: return "twist clockwise and back (a save: wheel or E, then back)";
    case op::Action::Restore: return "twist counter-clockwise and back (a restore: wheel or Q, then back)";
    case op::Action::Gripper: return "press GRIPPER (key 2)";
    case op::Action::Link: return "circle (a link: a horizontal circle of about 5 cm radius back to where you began)";
    case op::Action::Branch:
      return expect == "s0" ? "press BRANCH (key 3; the camera sees nothing there: the free case)" : "press BRANCH (key 3)";
    case op::Action::Guide: return "guide the gripper there";
  }
  return "?";
}

// The step a label names (the state it creates), in any case of the plan.
const op::PlanStep* step_labelled(const op::Plan& plan, const std::string& label, int* case_index = nullptr) {
  for (int c = 0; c < int(plan.cases.size()); ++c)
    for (const auto& s : plan.cases[c].steps)
      if (s.label == label) {
        if (case_index) *case_index = c;
        return &s;
      }
  return nullptr;
}

// Where the arm is when step j of case c is done, for a step without a place of its own: the
// place of the latest step before it with one (`guide`: the trainee must guide the arm there
// first, e.g. back over the next cross after a circle), or where the case starts (the state it
// is taught from).
struct Where {
  const op::PlaceRef* at = nullptr;
  bool guide_first = false;
  int case_index = -1;
};
Where where_before(const op::Plan& plan, int c, int j) {
  const auto& steps = plan.cases[c].steps;
  bool moved_away = false;  // a circle (link) moved the arm since that place
  for (int k = j - 1; k >= 0; --k) {
    if (steps[k].action == op::Action::Link) moved_away = true;
    if (steps[k].at) return {&*steps[k].at, moved_away || steps[k].action == op::Action::Guide, c};
  }
  int from_case = -1;
  if (const op::PlanStep* s = step_labelled(plan, plan.cases[c].when_state, &from_case); s && s->at) return {&*s->at, false, from_case};
  return {};
}

}  // namespace

std::string place_words(const op::PlaceRef& at, const task::Scenario& s, const std::string& object_class) {
  const Eigen::Vector3d& o = at.xyz;
  const bool centred = std::hypot(o.x(), o.y()) < 0.005;
  switch (at.frame) {
    case op::PlaceRef::Frame::Object: {
      const auto* c = find_class(s, object_class);
      const std::string w = object_word(c);
      const double top = o.z() - half_height(c), table = o.z() + half_height(c);
      if (top >= 0.002) return cm(top) + " above the top of the " + w + " (" + cm(table) + " above the table)";
      return "with the fingers around the " + w + ", " + cm(table) + " above the table";
    }
    case op::PlaceRef::Frame::Fixture: {
      const world::FixtureConfig* f = s.find_fixture(at.fixture);
      if (!f) break;  // the plan's loader checked the name; an edited scenario may not have it
      const std::string name = fixture_words(*f, s);
      switch (f->kind) {
        case world::FixtureKind::Marks:
          return "over " + mark_words(*f, at.mark, s) + ", " + cm(o.z()) + " above the table";
        case world::FixtureKind::Container: {
          const double table = f->rim_height + o.z();
          const std::string where = centred ? "over the middle of the " + name : "over the " + name;
          if (o.z() >= 0) return where + ", " + cm(o.z()) + " above its rim (" + cm(table) + " above the table)";
          return "inside the " + name + ", " + cm(-o.z()) + " below its rim (" + cm(table) + " above the table)";
        }
        case world::FixtureKind::Area:
          if (centred) return "over the middle of the " + name + ", " + cm(o.z()) + " above the table";
          return "over the " + name + " (" + cm(o.x()) + ", " + cm(o.y()) + " from its middle), " + cm(o.z()) + " above the table";
      }
      break;
    }
    case op::PlaceRef::Frame::Table:
    case op::PlaceRef::Frame::World: {
      const Eigen::Vector3d p = op::resolve_place(at, s);
      char b[96];
      std::snprintf(b, sizeof b, "at x = %.2f m, y = %.2f m, ", p.x(), p.y());
      return b + cm(p.z()) + " above the table";
    }
  }
  return "?";
}

std::string hint_answer(const op::Diagnosis& d, const op::Plan& plan, const task::Scenario& s, const HintContext& now) {
  if (d.kind == op::DiagnosisKind::Correct) return d.message + ": press RUN, then Score.";
  if (d.plan_case < 0 || d.plan_case >= int(plan.cases.size()) || d.plan_step < 0 ||
      d.plan_step >= int(plan.cases[d.plan_case].steps.size()))
    return d.message;
  const op::PlanCase& pc = plan.cases[d.plan_case];
  const op::PlanStep& step = pc.steps[d.plan_step];
  const std::string sees = pc.sees;
  const std::string thing = object_word(find_class(s, sees));

  // Where and how, for the step the diagnosis names.
  std::string todo;
  if (step.at) {
    todo = "guide the gripper " + place_words(*step.at, s, sees) + ", hold still, then " + how(d.action, step.expect);
  } else if (d.action == op::Action::Link) {
    int tc = -1;
    const op::PlanStep* target = step_labelled(plan, step.link_to, &tc);
    const std::string target_state = d.link_to_state.empty() ? std::string("the state it loops back to") : d.link_to_state;
    todo = "circle about " + cm(plan.link_circle_height) + " above where " + target_state + " was taught";
    if (target && target->at) todo += " (" + place_words(*target->at, s, plan.cases[tc].sees) + ")";
    todo += ": a horizontal circle of about 5 cm radius back to where you began";
  } else {
    const Where w = where_before(plan, d.plan_case, d.plan_step);
    const std::string place = w.at ? place_words(*w.at, s, w.case_index >= 0 ? plan.cases[w.case_index].sees : sees) : "";
    if (!w.at) todo = how(d.action, step.expect);
    else if (w.guide_first) todo = "first guide the gripper back " + place + ", hold still, then " + how(d.action, step.expect);
    else todo = "with the gripper where it is (" + place + "), " + how(d.action, step.expect);
  }

  const world::FixtureConfig* area = s.find_fixture(s.arrivals.area);
  const std::string arrival = area ? fixture_words(*area, s) : std::string("arrival area");
  const std::string in_state = d.at_state;
  const bool there = now.current_state == in_state;
  switch (d.kind) {
    case op::DiagnosisKind::NextAction: {
      std::string m = "So far so good. Next, in " + in_state + ": " + todo + ".";
      if (!there) m += " (Programming is now in " + now.current_state + ", not " + in_state + ".)";
      return m;
    }
    case op::DiagnosisKind::MissingCase: {
      std::string m = "What to do with a " + thing + " is not taught yet. ";
      if (there) m += "The program waits in " + in_state + " now: with a " + thing + " in the " + arrival + ", " + todo + ".";
      else m += "Press RUN: the program runs until it waits in " + in_state + " with a " + thing + " in view; then " + todo + ".";
      return m;
    }
    case op::DiagnosisKind::WrongLink:
      return "The link from " + in_state + " goes to " + d.wrong_state + ", it should go to " +
             (d.link_to_state.empty() ? std::string("an earlier state") : d.link_to_state) + ": " +
             (d.needs_undo() ? "undo back to " + d.undo_to + " (" + std::to_string(d.undo_transitions) + " transition(s)), then " : "") +
             todo + ".";
    default:
      return d.message + ". Then, in " + in_state + ": " + todo + ".";
  }
}

}  // namespace ersa::train
