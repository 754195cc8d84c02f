#include "batch/score.hpp"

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

// A count given as a number or as a list of events.
std::optional<int> count_of(const nlohmann::json& j, const char* key) {
  if (!j.contains(key)) return std::nullopt;
  const auto& v = j[key];
  if (v.is_number()) return v.get<int>();
  if (v.is_array()) return static_cast<int>(v.size());
  if (v.is_object() && v.contains("count") && v["count"].is_number()) return v["count"].get<int>();
  return std::nullopt;
}

}  // namespace

Expected<bool> read_teach_json(const std::string& path, ParticipantRow& row) {
  std::ifstream probe(path);
  if (!probe) return true;
  auto j = read_json(path);
  if (!j) return j.error();
  try {
    row.hints = count_of(*j, "hints");
    row.undos = count_of(*j, "undos");
    if (j->contains("teach_time_s") && (*j)["teach_time_s"].is_number())
      row.teach_time_s = (*j)["teach_time_s"].get<double>();
    if (j->contains("errors")) {
      const auto& e = (*j)["errors"];
      if (e.is_object()) {
        for (auto it = e.begin(); it != e.end(); ++it)
          if (it.value().is_number()) row.errors[it.key()] = it.value().get<int>();
          else if (it.value().is_array()) row.errors[it.key()] = static_cast<int>(it.value().size());
      } else if (e.is_array()) {  // a list of {type: ...} events
        for (const auto& ev : e)
          if (ev.is_object() && ev.contains("type")) ++row.errors[ev["type"].get<std::string>()];
      }
    }
  } catch (const nlohmann::json::exception& e) {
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
