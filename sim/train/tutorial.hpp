// The training tutorial (scenarios/tutorial.yaml, format in docs/training.md): the study's
// introduction as steps, each explained and then tried. A step passes when the session reports
// what it asks for: a feedback event of the programmer (kind + code) or a page event (grab).
#pragma once

#include <string>
#include <vector>

#include "ersa/expected.hpp"
#include "ersa/interface.hpp"
#include "ersa/programmer.hpp"

namespace ersa::train {

struct TutorialStep {
  std::string id, title, text;
  // Passed by a feedback event of this kind (applied, warning, refused, run, gesture) and code
  // (empty: any code), or, when `event` is set, by that page event ("grab").
  std::string feedback_kind, code, event;
};

struct Tutorial {
  std::string title;
  std::vector<TutorialStep> steps;
};

ersa::Expected<Tutorial> load_tutorial_file(const std::string& path);
ersa::Expected<Tutorial> load_tutorial_string(const std::string& yaml, const std::string& file_name);

// The tutorial as the interface has it: a step that teaches a command the interface gives by
// an interface gesture (its pass is that command, applied) says how to make the gesture on the
// page instead of which button to press. The paper's interface leaves every step as written.
Tutorial for_interface(Tutorial tutorial, const ersa::Interface& interface);
// How a gesture is made on the training page (drag, Shift, wheel, keys).
std::string how_on_the_page(ersa::GestureKind gesture);

// Progress through a tutorial: which step is current, which passed.
class TutorialProgress {
 public:
  explicit TutorialProgress(const Tutorial* t = nullptr) : t_(t) {}
  void start() { active_ = t_ && !t_->steps.empty(), step_ = 0; }
  void stop() { active_ = false; }
  // Returns true when the current step passed (and moves on).
  bool on_feedback(const ersa::FeedbackEvent& e);
  bool on_event(const std::string& event);
  void skip();
  bool active() const { return active_; }
  bool finished() const { return t_ && step_ >= int(t_->steps.size()); }
  int step() const { return step_; }
  int passed() const { return passed_; }

 private:
  void advance();
  const Tutorial* t_;
  bool active_ = false;
  int step_ = 0, passed_ = 0;
};

}  // namespace ersa::train
