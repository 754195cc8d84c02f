// The teaching plan's cases are taught with objects of their class whatever the attendant brings:
// an arrival order other than the plan's (the other class first) has the researcher take the
// object away, and a used-up arrival list has the researcher put one in. Without that, an expert
// teaches the dip case with the cube that comes first and gives up on the restore, and with one
// arrival only the place case gives up with "never stuck at observe". Whole teach sessions
// (~15 s CPU each).
#include <gtest/gtest.h>

#include "shipped_inputs.hpp"

#include "ersa/program_json.hpp"
#include "operator/diagnosis.hpp"
#include "operator/virtual_operator.hpp"

namespace ersa::op {
namespace {

using test::notes_of;

TeachResult teach_expert_with_arrivals(const std::vector<std::string>& sequence) {
  task::Scenario scenario = test::study_scenario();
  scenario.arrivals.mode = task::ArrivalsConfig::Mode::List;
  scenario.arrivals.sequence = sequence;
  TeachOptions opt;
  opt.seed = 1;
  opt.keyframes = false;
  auto r = teach(scenario, test::shipped_plan(), test::shipped_profile("expert"), opt);
  if (!r) throw std::runtime_error(r.error().message);
  return std::move(*r);
}

void expect_correct(const TeachResult& r) {
  const std::string notes = notes_of(r.stats);
  EXPECT_EQ(r.stats.outcome, "completed") << notes;
  EXPECT_EQ(r.stats.hints, 0) << notes;
  const Diagnosis d = diagnose(r.program, r.program.initial_state(), false, test::shipped_plan());
  EXPECT_EQ(d.kind, DiagnosisKind::Correct) << d.message << "; " << notes;
}

}  // namespace

TEST(ArrivalTeach, ACubeArrivingFirstIsTakenAwayForTheDipCase) {
  const TeachResult r = teach_expert_with_arrivals({"place", "dip", "dip", "place", "place", "dip"});
  const std::string notes = notes_of(r.stats);
  EXPECT_NE(notes.find("researcher took the place object 2 out of the rectangle (the case needs a dip object)"), std::string::npos)
      << notes;
  expect_correct(r);
}

TEST(ArrivalTeach, WhenNoObjectArrivesTheResearcherPutsInTheCasesObject) {
  const TeachResult r = teach_expert_with_arrivals({"dip"});
  const std::string notes = notes_of(r.stats);
  EXPECT_NE(notes.find("no object arrived: the researcher put a place object"), std::string::npos) << notes;
  expect_correct(r);
}

}  // namespace ersa::op
