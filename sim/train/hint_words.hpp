// The researcher's answer as the training page says it: the diagnosis of the program so far
// (operator/diagnosis.hpp) turned into what a first-time trainee can act on. Places are named in
// the cell's words ("over the second cross from the right, 24 cm above the table", "3 cm above
// the top of the cube"), with the heights the page's readout shows; states by the names the
// page's diagram shows (s1, s19), never the plan's labels; and a step done where the arm must be
// first (a BRANCH over the next cross, after the circle back to the cross check) says where that
// is. The virtual operator keeps the diagnosis' own message (its sessions do not change).
#pragma once

#include <string>

#include "operator/diagnosis.hpp"
#include "operator/plan.hpp"
#include "task/scenario.hpp"

namespace ersa::train {

struct HintContext {
  std::string current_state;   // where programming is now (the page's "current")
  bool branch_pending = false; // BRANCH pressed, its input not used yet
};

// What the researcher says for diagnosis d of the program taught so far.
std::string hint_answer(const op::Diagnosis& d, const op::Plan& plan, const task::Scenario& scenario, const HintContext& now);

// The place of the plan in the cell's words: "over the middle of the arrival rectangle, 50 cm
// above the table", "over the second cross from the right, 24 cm above the table", ...
// `object_class`: the class of the object a Frame::Object place is relative to.
std::string place_words(const op::PlaceRef& at, const task::Scenario& scenario, const std::string& object_class);

}  // namespace ersa::train
