// result.json and trace.jsonl of one run (docs/running.md lists every field).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "ersa/program.hpp"
#include "study/cell_run.hpp"
#include "study/pacu.hpp"

namespace study {

struct ResultMeta {
  std::string scenario_file, program_file, schedule;  // as given on the command line
  std::uint64_t seed = 0;
  std::string perception;                            // "ground_truth" or "wrist_camera"
  nlohmann::json image_check = nlohmann::json::object();  // filled by whoever analysed the top camera
};

ProgramQuality program_quality(const TaskReport& report);
nlohmann::json result_to_json(const CellRunOutput& out, const ResultMeta& meta, const Rubric& rubric);
// One JSON line per fired transition: step, t, from, to, input, update, target, moved, outcome.
std::string trace_to_jsonl(const ersa::Program& program, const ersa::RunResult& run);

}  // namespace study
