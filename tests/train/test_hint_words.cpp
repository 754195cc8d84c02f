// The researcher's answers as the training page says them (train/hint_words.hpp), on programs
// built from the shipped plan step by step with the page's state names (s1, s2, ...): each says
// where to do the next step in the cell's words, names no plan label, and after the circle back
// to the cross check says to guide back over the next cross before BRANCH.
#include "ersa_source_dir.hpp"
#include <gtest/gtest.h>

#include <map>

#include "operator/diagnosis.hpp"
#include "operator/plan.hpp"
#include "train/hint_words.hpp"
#include "task/scenario_yaml.hpp"

namespace ersa::train {
namespace {

using op::Action;

const op::Plan& plan() {
  static const op::Plan p = [] {
    auto r = op::load_plan_file(ERSA_SOURCE_DIR "/scenarios/dip_or_place.plan.yaml");
    if (!r) throw std::runtime_error(r.error().message);
    return *r;
  }();
  return p;
}
const task::Scenario& scenario() {
  static const task::Scenario s = [] {
    auto r = task::load_scenario_file(ERSA_SOURCE_DIR "/scenarios/dip_or_place.yaml");
    if (!r) throw std::runtime_error(r.error().message);
    return *r;
  }();
  return s;
}

struct Built {
  Program program;
  std::string current;
  StateId current_id = 0;
  bool pending = false;
};

// The plan taught perfectly for `transitions` transitions, states named as the programmer names
// them (start, then s1, s2, ...); `branch_last`: also the next BRANCH pressed, if the next
// step is one.
Built teach(int transitions, bool branch_last = false) {
  ProgramSpec s;
  s.states.push_back({"start", std::nullopt});
  s.variables = 1;
  std::map<std::string, StateId> st{{"start", 0}};
  StateId cur = 0;
  std::optional<Input> pending = std::nullopt;
  auto done = [&] { return int(s.transitions.size()) >= transitions; };
  for (int c = 0; c < int(plan().cases.size()) && !done(); ++c) {
    const op::PlanCase& pc = plan().cases[c];
    cur = st.at(pc.when_state);
    for (int j = 0; j < int(pc.steps.size()) && !done(); ++j) {
      const op::PlanStep& step = pc.steps[j];
      if (step.action == Action::Guide) continue;
      if (step.action == Action::Branch) {
        if (step.expect == "s0") pending = Input::no_object();
        else {
          s.inputs.push_back({step.label, {}});
          pending = Input::branch(int(s.inputs.size()) - 1);
        }
        continue;
      }
      Transition t;
      t.from = cur;
      t.input = pending.value_or(Input::epsilon());
      pending.reset();
      switch (step.action) {
        case Action::AbsoluteMove: t.update = Update::absolute({}); break;
        case Action::ObjectMove: t.update = Update::relative_to_object({}); break;
        case Action::Save: t.update = Update::save(1); break;
        case Action::Restore: t.update = Update::restore(1); break;
        default: t.update = Update::relative({}); break;
      }
      if (step.action == Action::Link) {
        t.to = st.at(step.link_to);
      } else {
        s.states.push_back({"s" + std::to_string(s.states.size()), std::nullopt});
        t.to = StateId(s.states.size()) - 1;
        st[step.label] = t.to;
      }
      s.transitions.push_back(t);
      cur = t.to;
    }
  }
  Built b;
  b.program = Program(s);
  b.current_id = cur;
  b.current = s.states[cur].name;
  b.pending = branch_last || pending.has_value();
  return b;
}

struct Answer {
  op::Diagnosis d;
  std::string text;
};
Answer ask(const Built& b, const std::string& current = "") {
  Answer a;
  a.d = op::diagnose(b.program, b.current_id, b.pending, plan());
  a.text = hint_answer(a.d, plan(), scenario(), {current.empty() ? b.current : current, b.pending});
  return a;
}

// No label of the plan (its states' and cases' names) appears in an answer: the page never shows them.
void expect_no_plan_label(const std::string& answer) {
  for (const auto& c : plan().cases) {
    EXPECT_EQ(answer.find("'" + c.name + "'"), std::string::npos) << answer;
    for (const auto& s : c.steps)
      if (!s.label.empty()) {
        EXPECT_EQ(answer.find(s.label), std::string::npos) << s.label << " in: " << answer;
      }
  }
}

TEST(HintWords, TheFirstHintSaysWhereAboveTheRectangleAndHow) {
  const Answer a = ask(teach(0));
  EXPECT_EQ(a.d.kind, op::DiagnosisKind::NextAction);
  EXPECT_NE(a.text.find("over the middle of the arrival rectangle, 50 cm above the table"), std::string::npos) << a.text;
  EXPECT_NE(a.text.find("pin down"), std::string::npos) << a.text;
  expect_no_plan_label(a.text);
}

TEST(HintWords, AfterTheCircleBackToTheCrossCheckTheBranchIsOverTheNextCross) {
  // The dip case (15 transitions), then the place case up to the link back to the cross check
  // (place_above .. cross_next and the link: 7).
  const Built b = teach(22);
  const Answer a = ask(b);
  ASSERT_EQ(a.d.kind, op::DiagnosisKind::NextAction) << a.d.message;
  ASSERT_EQ(a.d.action, Action::Branch) << a.d.message;
  EXPECT_EQ(a.d.at_state, b.current) << "the link went back to the cross check, where programming is";
  EXPECT_NE(a.text.find("first guide the gripper back over the second cross from the right, 24 cm above the table"), std::string::npos)
      << a.text;
  EXPECT_NE(a.text.find("press BRANCH"), std::string::npos) << a.text;
  EXPECT_NE(a.text.find("in " + b.current), std::string::npos) << a.text;
  expect_no_plan_label(a.text);
  // BRANCH pressed there: next, down to the free cross (a pin up), still where.
  const Answer p = ask(teach(22, true));
  EXPECT_EQ(p.d.action, Action::RelativeMove) << p.d.message;
  EXPECT_NE(p.text.find("over the second cross from the right, 2.7 cm above the table"), std::string::npos) << p.text;
  EXPECT_NE(p.text.find("pin up"), std::string::npos) << p.text;
}

TEST(HintWords, ANewCaseWhereTheProgramAlreadyWaitsNeedsNoRun) {
  const Built b = teach(15);  // the dip case, linked back to observe (s1)
  ASSERT_EQ(b.current, "s1");
  const Answer a = ask(b);
  ASSERT_EQ(a.d.kind, op::DiagnosisKind::MissingCase) << a.d.message;
  EXPECT_NE(a.text.find("waits in s1 now"), std::string::npos) << a.text;
  EXPECT_EQ(a.text.find("RUN"), std::string::npos) << a.text;
  EXPECT_NE(a.text.find("cube"), std::string::npos) << a.text;
  EXPECT_NE(a.text.find("press BRANCH"), std::string::npos) << a.text;
  expect_no_plan_label(a.text);
  // Programming elsewhere (after a run that ended in another state): RUN until it waits there.
  const Answer r = ask(b, "start");
  EXPECT_NE(r.text.find("Press RUN"), std::string::npos) << r.text;
  EXPECT_NE(r.text.find("waits in s1"), std::string::npos) << r.text;
}

TEST(HintWords, PlacesAreInTheCellsWords) {
  // Every step of the plan that has a place says it without coordinates.
  for (const auto& c : plan().cases)
    for (const auto& s : c.steps)
      if (s.at) {
        const std::string w = place_words(*s.at, scenario(), c.sees);
        EXPECT_EQ(w.find("x ="), std::string::npos) << w;
        EXPECT_NE(w.find("above the table"), std::string::npos) << w;
      }
  const auto& dip = plan().cases[0].steps;
  EXPECT_EQ(place_words(*dip[2].at, scenario(), "dip"), "7.5 cm above the top of the cylinder (13.5 cm above the table)");
  EXPECT_EQ(place_words(*dip[8].at, scenario(), "dip"), "inside the container, 0.5 cm below its rim (9.5 cm above the table)");
  // A link says where to circle: above where its target state was taught, in the cell's words.
  const Answer l = ask(teach(14));
  ASSERT_EQ(l.d.action, Action::Link) << l.d.message;
  EXPECT_NE(l.text.find("circle about 1 cm above where s1 was taught (over the middle of the arrival rectangle, 50 cm above the table)"),
            std::string::npos) << l.text;
}

// Other tasks' fixtures by their scenario names (scenarios/two_baths.yaml), and a row of marks
// that runs along x by its number.
TEST(HintWords, PlacesNameTheScenariosFixtures) {
  auto r = task::load_scenario_file(ERSA_SOURCE_DIR "/scenarios/two_baths.yaml");
  ASSERT_TRUE(r) << r.error().message;
  task::Scenario s = *r;
  op::PlaceRef above_bath{op::PlaceRef::Frame::Fixture, {0.0, 0.0, 0.05}, "bath_a", -1, 0};
  EXPECT_EQ(place_words(above_bath, s, "red"), "over the middle of the bath a, 5 cm above its rim (15 cm above the table)");
  op::PlaceRef in_bath{op::PlaceRef::Frame::Fixture, {0.02, 0.0, -0.01}, "bath_b", -1, 0};
  EXPECT_EQ(place_words(in_bath, s, "green"), "inside the bath b, 1 cm below its rim (9 cm above the table)");
  op::PlaceRef arrival{op::PlaceRef::Frame::Fixture, {0.0, 0.0, 0.30}, s.arrivals.area, -1, 0};
  EXPECT_EQ(place_words(arrival, s, "red"), "over the middle of the arrival rectangle, 30 cm above the table");

  world::FixtureConfig row;
  row.name = "shelf_row";
  row.kind = world::FixtureKind::Marks;
  row.positions = {{0.30, -0.20}, {0.40, -0.20}, {0.50, -0.20}};
  s.fixtures.push_back(row);
  op::PlaceRef mark{op::PlaceRef::Frame::Fixture, {0.0, 0.0, 0.04}, "shelf_row", 1, 0};
  EXPECT_EQ(place_words(mark, s, "red"), "over cross 2 of the shelf row, 4 cm above the table");
  row.name = "row_left";
  row.positions = {{0.30, 0.10}, {0.30, 0.20}};
  s.fixtures.push_back(row);
  mark.fixture = "row_left";
  mark.mark = 0;
  EXPECT_EQ(place_words(mark, s, "red"), "over the first cross from the left, 4 cm above the table");
}

}  // namespace
}  // namespace ersa::train
