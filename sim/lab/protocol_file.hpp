// A study protocol (docs/formats/lab-protocol.md): what a participant of `ersa lab` goes through, in
// order: consent, introduction, the tutorial, a practice phase, the task with its time limit, the
// questionnaires, a thank-you page. Paths in the file are relative to the file.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "ersa/expected.hpp"
#include "lab/questionnaire.hpp"

namespace ersa::lab {

struct TextPage {
  std::string title, text;
};

struct TimedPhase {
  std::string title, text;
  double time_limit_s = 0;  // simulated (= wall-clock, paced) time; 0: no limit
};

struct LabProtocol {
  std::string file;
  std::string title;
  std::string scenario;       // resolved paths
  std::string plan;           // empty: the scenario's plan beside it
  std::string tutorial_file;  // empty: the shipped tutorial
  std::string schedule;       // empty: the shipped test schedule
  std::string condition;      // participants.csv's condition column
  TextPage consent;
  std::string agree = "I agree", decline = "I do not agree";
  TextPage introduction;
  std::optional<TextPage> tutorial;  // the training page's tutorial, in the practice cell
  std::optional<TimedPhase> practice;
  TimedPhase task;
  std::vector<Questionnaire> questionnaires;
  TextPage thanks;
};

enum class PhaseKind { Consent, Introduction, Tutorial, Practice, Task, Questionnaire, Thanks };
constexpr auto enum_table(PhaseKind) {
  return std::array{std::pair{PhaseKind::Consent, "consent"},   std::pair{PhaseKind::Introduction, "introduction"},
                    std::pair{PhaseKind::Tutorial, "tutorial"}, std::pair{PhaseKind::Practice, "practice"},
                    std::pair{PhaseKind::Task, "task"},         std::pair{PhaseKind::Questionnaire, "questionnaire"},
                    std::pair{PhaseKind::Thanks, "thanks"}};
}

struct Phase {
  PhaseKind kind;
  std::string id;         // consent, introduction, ..., questionnaire:ID
  int questionnaire = -1;  // index into LabProtocol::questionnaires
};

// The phases of a protocol, in order.
std::vector<Phase> phases_of(const LabProtocol& p);

// Loads and checks a protocol and every file it names (scenario, plan, tutorial, schedule exist;
// questionnaires load): an error names the file, line and field.
ersa::Expected<LabProtocol> load_protocol_file(const std::string& path);

}  // namespace ersa::lab
