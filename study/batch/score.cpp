#include "batch/score.hpp"

#include "ersa/fields_json.hpp"
#include "study/teach_report.hpp"

#include <fstream>
#include <map>

namespace ersa::batch {
namespace {

Expected<nlohmann::json> read_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) return make_error(path + ": cannot read");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    return make_error(path + ": not valid JSON: " + e.what());
  }
}

}  // namespace

Expected<bool> read_teach_json(const std::string& path, ParticipantRow& row) {
  std::ifstream probe(path);
  if (!probe) return true;
  auto j = read_json(path);
  if (!j) return j.error();
  try {
    const auto t = fields::JsonReader::read<study::TeachReport>(*j);
    row.hints = t.hints;
    row.undos = t.undos;
    row.teach_time_s = t.teach_time_s;
    if (t.errors) row.errors = *t.errors;
    if (t.hints_by_kind) row.hints_by_kind = *t.hints_by_kind;
    row.repairs = t.repairs;
    row.outcome = t.outcome;
  } catch (const fields::JsonFieldError& e) {
    return make_error(path + ": " + e.what());
  }
  return true;
}

study::ProgramQuality program_quality_of(const nlohmann::json& result) {
  const int total = result.value("objects_total", 0);
  const int correct = result.value("objects_correct", 0);
  if (total > 0 && correct == total) return study::ProgramQuality::Correct;
  std::map<std::string, std::pair<int, int>> per_class;  // arrived-or-scheduled, correct
  if (result.contains("objects") && result["objects"].is_array())
    for (const auto& o : result["objects"]) {
      const std::string cls = o.value("class", o.value("class_name", std::string("?")));
      auto& c = per_class[cls];
      ++c.first;
      if (o.value("outcome", std::string()) == "correct" || o.value("correct", false)) ++c.second;
    }
  for (const auto& [cls, c] : per_class)
    if (c.first > 0 && c.second == c.first) return study::ProgramQuality::Partial;
  return study::ProgramQuality::None;
}

Expected<bool> read_result_json(const std::string& path, const study::Rubric& rubric, ParticipantRow& row) {
  auto j = read_json(path);
  if (!j) return j.error();
  try {
    if (!j->contains("objects_total") || !j->contains("objects_correct"))
      return make_error(path + ": objects_total / objects_correct missing");
    row.objects_total = (*j)["objects_total"].get<int>();
    row.objects_correct = (*j)["objects_correct"].get<int>();
    row.end_reason = j->value("end_reason", std::string());
    // ersa run judges program quality with the task checker's own rule; recompute only if absent.
    study::ProgramQuality q = program_quality_of(*j);
    if (j->contains("pacu") && (*j)["pacu"].contains("program") && (*j)["pacu"]["program"].is_string()) {
      const std::string p = (*j)["pacu"]["program"].get<std::string>();
      q = p == "correct" ? study::ProgramQuality::Correct
          : p == "partial" ? study::ProgramQuality::Partial
                           : study::ProgramQuality::None;
    }
    row.program_quality = study::to_string(q);
    study::PacuInput in;
    in.program = q;
    in.hints = row.hints.value_or(0);
    in.self_corrections = row.undos.value_or(0);
    row.pacu_level = study::pacu_level(rubric, in);
  } catch (const nlohmann::json::exception& e) {
    return make_error(path + ": " + e.what());
  }
  return true;
}

}  // namespace ersa::batch
