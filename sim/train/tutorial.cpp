#include "train/tutorial.hpp"

#include <cctype>

#include <fstream>
#include <sstream>
#include <array>
#include <optional>
#include <utility>

#include "config/fields_yaml.hpp"

namespace ersa::train {
namespace {

// The tutorial file as written (docs/training.md), declared once.
enum class PassFeedback { Applied, Warning, Refused, Run, Gesture };
constexpr auto enum_table(PassFeedback) {
  return std::array{std::pair{PassFeedback::Applied, "applied"}, std::pair{PassFeedback::Warning, "warning"},
                    std::pair{PassFeedback::Refused, "refused"}, std::pair{PassFeedback::Run, "run"},
                    std::pair{PassFeedback::Gesture, "gesture"}};
}
enum class PageEvent { Grab };
constexpr auto enum_table(PageEvent) { return std::array{std::pair{PageEvent::Grab, "grab"}}; }

struct PassFile {
  std::optional<PassFeedback> feedback;
  std::string code;
  std::optional<PageEvent> event;
  template <class V>
  void describe(V& v) {
    v("feedback", feedback, {.doc = "passed by a feedback event of this kind"});
    v("code", code, {.doc = "... with this code (empty: any)"});
    v("event", event, {.doc = "or by this page event"});
  }
};

struct StepFile {
  std::string id, title, text;
  PassFile pass;
  template <class V>
  void describe(V& v) {
    v("id", id, {.required = true, .doc = "step id"});
    v("title", title, {.required = true, .doc = "shown as the step's heading"});
    v("text", text, {.required = true, .doc = "what to do"});
    v("pass", pass, {.required = true, .doc = "when the step is passed"});
  }
};

struct TutorialFile {
  int version = 1;
  std::string title;
  std::vector<StepFile> steps;
  template <class V>
  void describe(V& v) {
    v("version", version, {.min = 1, .max = 1, .required = true, .doc = "format version"});
    v("title", title, {.doc = "the tutorial's title"});
    v("steps", steps, {.required = true, .doc = "the steps, in order"});
  }
};

}  // namespace

ersa::Expected<Tutorial> load_tutorial_string(const std::string& text, const std::string& file) {
  try {
    config::YamlReader r(file);
    TutorialFile f;
    r.read(config::parse_yaml(text, file), f);
    if (f.steps.empty()) r.fail(r.mark_of("steps"), "steps", "must be a non-empty list");
    Tutorial t;
    t.title = f.title;
    for (std::size_t i = 0; i < f.steps.size(); ++i) {
      const StepFile& s = f.steps[i];
      const std::string field = "steps[" + std::to_string(i) + "].pass";
      if (s.pass.feedback.has_value() == s.pass.event.has_value())
        r.fail(r.mark_of(field), field, "give exactly one of 'feedback' or 'event'");
      TutorialStep st;
      st.id = s.id, st.title = s.title, st.text = s.text;
      if (s.pass.event) st.event = fields::enum_name(*s.pass.event);
      if (s.pass.feedback) st.feedback_kind = fields::enum_name(*s.pass.feedback), st.code = s.pass.code;
      t.steps.push_back(std::move(st));
    }
    return t;
  } catch (const config::ConfigError& e) {
    return ersa::Error{e.what()};
  }
}

ersa::Expected<Tutorial> load_tutorial_file(const std::string& path) {
  try {
    return load_tutorial_string(config::read_text_file(path, "tutorial"), path);
  } catch (const config::ConfigError& e) {
    return ersa::Error{e.what()};
  }
}

void TutorialProgress::advance() {
  ++step_;
  ++passed_;
  if (finished()) active_ = false;
}

bool TutorialProgress::on_feedback(const ersa::FeedbackEvent& e) {
  if (!active_ || finished()) return false;
  const TutorialStep& s = t_->steps[step_];
  if (!s.event.empty() || s.feedback_kind != ersa::to_string(e.kind)) return false;
  if (!s.code.empty() && s.code != e.code) return false;
  // A gesture only counts when it was recognized, not "almost" made.
  const auto* g = e.get<ersa::GestureHeard>();
  if (e.kind == ersa::FeedbackKind::Gesture && !(g && g->verdict == ersa::SegmentVerdict::Gesture)) return false;
  advance();
  return true;
}

bool TutorialProgress::on_event(const std::string& event) {
  if (!active_ || finished()) return false;
  if (t_->steps[step_].event != event) return false;
  advance();
  return true;
}

void TutorialProgress::skip() {
  if (!active_ || finished()) return;
  ++step_;
  if (finished()) active_ = false;
}

std::string how_on_the_page(ersa::GestureKind g) {
  switch (g) {
    case ersa::GestureKind::Point:
      return "Hold the gripper still with the object straight below it, then nod: hold R for about a second and let go (the "
             "gripper tilts about 30 degrees and comes back), and hold still again.";
    case ersa::GestureKind::LiftTwice:
      return "From a standstill move the gripper up a few centimetres and back down twice in one go (Shift + drag up, down, up, "
             "down) without stopping in between, then hold still.";
    case ersa::GestureKind::TapTwice:
      return "From a standstill push the gripper down a few centimetres and back up twice in one go (Shift + drag down, up, down, "
             "up) without stopping in between, then hold still.";
    case ersa::GestureKind::Wiggle:
      return "While holding the gripper still, turn the last joint back and forth three times past where it started (E, Q Q, E "
             "E, Q, or the wheel down, up, down), then hold still.";
    default: return {};
  }
}

Tutorial for_interface(Tutorial t, const ersa::Interface& interface) {
  for (TutorialStep& s : t.steps) {
    if (s.feedback_kind != "applied" || s.code.empty()) continue;
    const auto command = ersa::command_kind_from_string(s.code);
    if (!command) continue;
    const auto g = interface.gesture_for(*command);
    if (!g || !ersa::is_interface_gesture(*g)) continue;
    std::string name = std::string(ersa::to_string(*command));
    for (const ersa::CommandNames& n : ersa::kCommands)
      if (n.kind == *command) name = n.spoken;
    name[0] = char(std::toupper(static_cast<unsigned char>(name[0])));
    s.title = name + " (" + ersa::spoken_gesture(*g) + ")";
    s.text = "In this interface the " + std::string(ersa::button_name(*command)) + " button is replaced by a gesture. " +
             how_on_the_page(*g);
  }
  return t;
}

}  // namespace ersa::train
