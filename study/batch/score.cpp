#include "batch/score.hpp"

#include "ersa/fields_json.hpp"
#include "study/result_json.hpp"
#include "study/teach_report.hpp"

#include <fstream>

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

Expected<bool> read_result_json(const std::string& path, const study::Rubric& rubric, ParticipantRow& row) {
  auto j = read_json(path);
  if (!j) return j.error();
  try {
    const study::RunReport r = study::run_report_from_json(*j);
    row.objects_total = r.objects_total;
    row.objects_correct = r.objects_correct;
    row.end_reason = r.end_reason;
    // ersa run judged program quality with the task checker's own rule; the level is the study's
    // rubric over it and this participant's hints and self-corrections.
    row.program_quality = study::to_string(r.pacu.program);
    study::PacuInput in;
    in.program = r.pacu.program;
    in.hints = row.hints.value_or(0);
    in.self_corrections = row.undos.value_or(0);
    row.pacu_level = study::pacu_level(rubric, in);
  } catch (const fields::JsonFieldError& e) {
    return make_error(path + ": " + e.what());
  }
  return true;
}

}  // namespace ersa::batch
