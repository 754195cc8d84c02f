#include "train/tutorial.hpp"

#include <fstream>
#include <sstream>
#include <yaml-cpp/yaml.h>

namespace ersa::train {
namespace {

std::string where(const std::string& file, const YAML::Node& n) {
  const auto m = n.Mark();
  return file + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

}  // namespace

ersa::Expected<Tutorial> load_tutorial_string(const std::string& text, const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    return ersa::Error{file + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) + ": " + e.msg};
  }
  if (!root.IsMap()) return ersa::Error{file + ": the tutorial must be a YAML mapping"};
  if (!root["version"] || root["version"].as<std::string>("") != "1")
    return ersa::Error{file + ": field 'version' must be 1"};
  Tutorial t;
  if (root["title"]) t.title = root["title"].as<std::string>("");
  const YAML::Node steps = root["steps"];
  if (!steps || !steps.IsSequence() || steps.size() == 0)
    return ersa::Error{file + ": field 'steps' must be a non-empty list"};
  static const char* kinds[] = {"applied", "warning", "refused", "run", "gesture"};
  for (const auto& s : steps) {
    if (!s.IsMap()) return ersa::Error{where(file, s) + ": a step must be a mapping"};
    TutorialStep st;
    for (const char* key : {"id", "title", "text"}) {
      if (!s[key] || !s[key].IsScalar()) return ersa::Error{where(file, s) + ": step field '" + key + "' is missing"};
    }
    st.id = s["id"].as<std::string>();
    st.title = s["title"].as<std::string>();
    st.text = s["text"].as<std::string>();
    const YAML::Node pass = s["pass"];
    if (!pass || !pass.IsMap()) return ersa::Error{where(file, s) + ": step '" + st.id + "' needs a 'pass' mapping"};
    if (pass["event"]) {
      st.event = pass["event"].as<std::string>("");
      if (st.event != "grab") return ersa::Error{where(file, pass["event"]) + ": pass.event must be 'grab'"};
    } else {
      if (!pass["feedback"]) return ersa::Error{where(file, pass) + ": pass needs 'feedback' (or 'event')"};
      st.feedback_kind = pass["feedback"].as<std::string>("");
      bool ok = false;
      for (const char* k : kinds) ok = ok || st.feedback_kind == k;
      if (!ok) return ersa::Error{where(file, pass["feedback"]) + ": pass.feedback must be one of applied, warning, refused, run, gesture"};
      if (pass["code"]) st.code = pass["code"].as<std::string>("");
    }
    t.steps.push_back(std::move(st));
  }
  return t;
}

ersa::Expected<Tutorial> load_tutorial_file(const std::string& path) {
  std::ifstream f(path);
  if (!f) return ersa::Error{path + ": cannot open"};
  std::stringstream ss;
  ss << f.rdbuf();
  return load_tutorial_string(ss.str(), path);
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
  if (e.kind == ersa::FeedbackKind::Gesture && e.data.value("verdict", "") != "gesture") return false;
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

}  // namespace ersa::train
