#include "lab/protocol_file.hpp"

#include <filesystem>
#include <set>

#include "config/fields_yaml.hpp"

namespace ersa::lab {
namespace {

struct PageFile {
  std::string title, text;
  template <class V>
  void describe(V& v) {
    v("title", title, {.required = true, .doc = "the page's heading"});
    v("text", text, {.required = true, .doc = "the page's text (paragraphs separated by blank lines)"});
  }
};

struct ConsentFile {
  std::string title, text, agree = "I agree", decline = "I do not agree";
  template <class V>
  void describe(V& v) {
    v("title", title, {.required = true, .doc = "the page's heading"});
    v("text", text, {.required = true, .doc = "the consent text"});
    v("agree", agree, {.doc = "the button that gives consent"});
    v("decline", decline, {.doc = "the button that declines: the session ends"});
  }
};

struct TimedFile {
  std::string title, text;
  double time_limit_s = 0;
  template <class V>
  void describe(V& v) {
    v("title", title, {.required = true, .doc = "the phase's heading"});
    v("text", text, {.required = true, .doc = "what the participant is asked to do"});
    v("time_limit_s", time_limit_s, {.unit = "s", .min = 0, .max = 86400, .doc = "the phase ends after this long (0: no limit)"});
  }
};

struct ProtocolFile {
  int version = 1;
  std::string title, scenario, plan, tutorial_file, schedule, condition;
  ConsentFile consent;
  PageFile introduction;
  std::optional<PageFile> tutorial;
  std::optional<TimedFile> practice;
  TimedFile task;
  std::vector<std::string> questionnaires;
  PageFile thanks;
  template <class V>
  void describe(V& v) {
    v("version", version, {.min = 1, .max = 1, .required = true, .doc = "format version"});
    v("title", title, {.required = true, .doc = "the study's title, shown on every page"});
    v("scenario", scenario, {.required = true, .doc = "the scenario YAML (relative to this file)"});
    v("plan", plan, {.doc = "teaching plan of the simulated researcher's diagnosis (default: the scenario's)"});
    v("tutorial_file", tutorial_file, {.doc = "tutorial steps (default: the shipped scenarios/tutorial.yaml)"});
    v("schedule", schedule, {.doc = "test schedule of the task's score (default: the shipped one)"});
    v("condition", condition, {.doc = "participants.csv's condition column"});
    v("consent", consent, {.required = true, .doc = "the consent page"});
    v("introduction", introduction, {.required = true, .doc = "the introduction page"});
    v("tutorial", tutorial, {.doc = "the tutorial phase (absent: none)"});
    v("practice", practice, {.doc = "the practice phase (absent: none)"});
    v("task", task, {.required = true, .doc = "the task"});
    v("questionnaires", questionnaires, {.doc = "questionnaire files, in the order asked"});
    v("thanks", thanks, {.required = true, .doc = "the last page"});
  }
};

}  // namespace

std::vector<Phase> phases_of(const LabProtocol& p) {
  std::vector<Phase> out{{PhaseKind::Consent, "consent"}, {PhaseKind::Introduction, "introduction"}};
  if (p.tutorial) out.push_back({PhaseKind::Tutorial, "tutorial"});
  if (p.practice) out.push_back({PhaseKind::Practice, "practice"});
  out.push_back({PhaseKind::Task, "task"});
  for (std::size_t i = 0; i < p.questionnaires.size(); ++i)
    out.push_back({PhaseKind::Questionnaire, "questionnaire:" + p.questionnaires[i].id, static_cast<int>(i)});
  out.push_back({PhaseKind::Thanks, "thanks"});
  return out;
}

ersa::Expected<LabProtocol> load_protocol_file(const std::string& path) {
  try {
    const std::string text = config::read_text_file(path, "protocol");
    config::YamlReader r(path);
    ProtocolFile f;
    r.read(config::parse_yaml(text, path), f);
    const std::filesystem::path dir = std::filesystem::path(path).parent_path();
    auto resolve = [&](const std::string& field, const std::string& rel) -> std::string {
      if (rel.empty()) return {};
      const std::filesystem::path p = std::filesystem::path(rel).is_absolute() ? std::filesystem::path(rel) : dir / rel;
      if (!std::filesystem::is_regular_file(p)) r.fail(r.mark_of(field), field, "no file " + p.string());
      return p.lexically_normal().string();
    };
    LabProtocol p;
    p.file = path;
    p.title = f.title;
    p.scenario = resolve("scenario", f.scenario);
    p.plan = resolve("plan", f.plan);
    p.tutorial_file = resolve("tutorial_file", f.tutorial_file);
    p.schedule = resolve("schedule", f.schedule);
    p.condition = f.condition;
    p.consent = {f.consent.title, f.consent.text};
    p.agree = f.consent.agree;
    p.decline = f.consent.decline;
    p.introduction = {f.introduction.title, f.introduction.text};
    if (f.tutorial) p.tutorial = TextPage{f.tutorial->title, f.tutorial->text};
    if (f.practice) p.practice = TimedPhase{f.practice->title, f.practice->text, f.practice->time_limit_s};
    p.task = {f.task.title, f.task.text, f.task.time_limit_s};
    if (p.task.time_limit_s <= 0) r.fail(r.mark_of("task.time_limit_s"), "task.time_limit_s", "the task needs a time limit above 0");
    p.thanks = {f.thanks.title, f.thanks.text};
    std::set<std::string> ids;
    for (std::size_t i = 0; i < f.questionnaires.size(); ++i) {
      const std::string field = "questionnaires[" + std::to_string(i) + "]";
      auto q = load_questionnaire_file(resolve(field, f.questionnaires[i]));
      if (!q) r.fail(r.mark_of(field), field, q.error().message);
      if (!ids.insert(q->id).second) r.fail(r.mark_of(field), field, "a second questionnaire with id '" + q->id + "'");
      p.questionnaires.push_back(std::move(*q));
    }
    return p;
  } catch (const config::ConfigError& e) {
    return ersa::Error{e.what()};
  }
}

}  // namespace ersa::lab
