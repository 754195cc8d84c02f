// result.json and trace.jsonl of one run (docs/running.md lists every field; the fields of
// result.json are declared in study/run_report.hpp).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "ersa/program.hpp"
#include "study/cell_run.hpp"
#include "study/pacu.hpp"
#include "study/run_report.hpp"

namespace study {

struct ResultMeta {
  std::string scenario_file, program_file, schedule;  // as given on the command line
  std::uint64_t seed = 0;
  std::string perception;                            // "ground_truth" or "wrist_camera"
  nlohmann::json image_check = nlohmann::json::object();  // filled by whoever analysed the top camera
};

ProgramQuality program_quality(const TaskReport& report);
RunReport run_report(const CellRunOutput& out, const ResultMeta& meta, const Rubric& rubric);
nlohmann::ordered_json to_json(const RunReport& r);
// Strict: unknown keys, wrong types and out-of-range values throw ersa::fields::JsonFieldError
// naming the JSON path.
RunReport run_report_from_json(const nlohmann::json& j);
// One JSON line per fired transition: step, t, from, to, input, update, target, moved, outcome.
std::string trace_to_jsonl(const ersa::Program& program, const ersa::RunResult& run);

}  // namespace study
