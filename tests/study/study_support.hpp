// Shared helpers of the study tests: the study scenario, the reference program and its mutants.
#pragma once

#include "ersa_source_dir.hpp"
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "ersa/program_json.hpp"
#include "study/cell_run.hpp"
#include "task/scenario_yaml.hpp"

namespace study::test {

inline task::Scenario study_scenario() {
  auto s = task::load_scenario_file(std::string(ERSA_SOURCE_DIR) + "/scenarios/dip_or_place.yaml");
  if (!s) throw std::runtime_error(s.error().message);
  return *s;
}

inline nlohmann::json reference_json() {
  std::ifstream f(std::string(ERSA_SOURCE_DIR) + "/scenarios/programs/dip_or_place.json");
  std::stringstream ss;
  ss << f.rdbuf();
  return nlohmann::json::parse(ss.str());
}

inline ersa::Program program_from(const nlohmann::json& j) {
  auto p = ersa::parse_program_json(j.dump(), "<test program>");
  if (!p) throw std::runtime_error(p.error().message);
  return *p;
}

inline nlohmann::json& transition(nlohmann::json& program, const std::string& from, const std::string& to) {
  for (auto& t : program["transitions"])
    if (t["from"] == from && t["to"] == to) return t;
  throw std::runtime_error("no transition " + from + " -> " + to);
}

inline CellRunOutput run(const task::Scenario& s, const ersa::Program& p, CellRunConfig cfg = {}) {
  auto out = run_in_cell(s, p, ground_truth_perception_factory(), cfg);
  if (!out) throw std::runtime_error(out.error().message);
  return *out;
}

inline std::string describe(const CellRunOutput& out) {
  std::ostringstream os;
  os << "end " << ersa::to_string(out.run.end) << " (" << out.run.message << ") at t=" << out.sim_time << " s, "
     << out.report.objects_correct << "/" << out.report.objects_total << " correct\n";
  for (const auto& o : out.report.objects)
    os << "  #" << o.arrival << " " << o.class_name << ": " << to_string(o.outcome) << " " << o.detail << " pos "
       << o.position_error_mm << " mm rot " << o.rotation_error_deg << " deg dipped " << o.dipped << " ("
       << o.dip_depth_mm << " mm) cross " << o.expected_cross << "\n";
  return os.str();
}

}  // namespace study::test
