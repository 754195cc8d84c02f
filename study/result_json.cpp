#include "study/result_json.hpp"

#include <cmath>
#include <set>

#include "ersa/fields_json.hpp"

namespace study {
namespace {
// Numbers rounded to a fixed resolution so the file is stable and readable.
double round_to(double v, double q) {
  const double inv = std::round(1.0 / q);
  return std::round(v * inv) / inv;
}

PoseReport pose_report(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  const Eigen::Vector3d p = X.translation();
  PoseReport r;
  r.position = {round_to(p.x(), 1e-6), round_to(p.y(), 1e-6), round_to(p.z(), 1e-6)};
  r.orientation = {round_to(q.w(), 1e-6), round_to(q.x(), 1e-6), round_to(q.y(), 1e-6), round_to(q.z(), 1e-6)};
  return r;
}

nlohmann::json pose_json(const Eigen::Isometry3d& X) { return ersa::fields::JsonWriter::write(pose_report(X)); }
}  // namespace

ProgramQuality program_quality(const TaskReport& r) {
  if (r.all_correct()) return ProgramQuality::Correct;
  std::set<std::string> classes;
  for (const auto& o : r.objects) classes.insert(o.class_name);
  for (const auto& c : classes)
    if (r.class_handled(c)) return ProgramQuality::Partial;
  return ProgramQuality::None;
}

RunReport run_report(const CellRunOutput& out, const ResultMeta& meta, const Rubric& rubric) {
  RunReport r;
  r.objects_total = out.report.objects_total;
  r.objects_correct = out.report.objects_correct;
  r.objects_not_counted = out.report.objects_not_counted;
  r.end_reason = std::string(ersa::to_string(out.run.end));
  r.end_message = out.run.message;
  if (out.run.end == ersa::RunEnd::MoveFailed) {
    r.move_outcome = std::string(ersa::to_string(out.last_move));
    r.move_message = out.last_move_message;
  }
  r.physics_faults = out.physics_faults;  // one entry per kind, [] when none (docs/physics.md#physics-faults)
  r.scenario = meta.scenario_file;
  r.program = meta.program_file;
  r.schedule = meta.schedule;
  r.seed = meta.seed;
  r.perception = meta.perception;
  r.sim_time = round_to(out.sim_time, 1e-3);
  r.physics_steps = out.physics_steps;
  r.transitions_fired = out.run.trace.size();
  char hash[32];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(out.final_state_hash));
  r.final_state_hash = hash;
  for (const auto& v : out.report.objects) {
    ObjectReport o;
    o.arrival = v.arrival;
    o.id = v.id;
    o.class_name = v.class_name;
    o.role = v.role;
    o.outcome = v.outcome;
    o.detail = v.detail;
    if (v.position_error_mm >= 0) o.errors.position_mm = round_to(v.position_error_mm, 1e-3);
    if (v.rotation_error_deg >= 0) o.errors.rotation_deg = round_to(v.rotation_error_deg, 1e-3);
    o.grasped = v.grasped;
    o.released = v.released;
    o.upright = v.upright;
    o.at_rest = v.at_rest;
    o.counted = v.counted;
    o.touching_robot = v.touching_robot;
    o.rests_on = v.rests_on;
    // The fields of the role's kind (task/roles.hpp).
    if (v.kind == task::RoleKind::DipAndReturn) {
      o.dipped = v.dipped;
      o.dip_depth_mm = round_to(v.dip_depth_mm, 1e-3);
    } else if (v.kind == task::RoleKind::PlaceOnFirstFree) {
      o.expected_cross = v.expected_cross;
    }
    if (v.X_pickup) o.pickup_pose = pose_report(*v.X_pickup);
    if (v.X_final) o.final_pose = pose_report(*v.X_final);
    r.objects.push_back(std::move(o));
  }
  PacuInput in;
  in.program = program_quality(out.report);
  r.pacu.level = pacu_level(rubric, in);
  r.pacu.program = in.program;
  r.pacu.note = "no programming session behind this run: hints and self-corrections counted as 0";
  r.pacu.assumption = rubric.label;
  r.image_check = meta.image_check;
  return r;
}

nlohmann::ordered_json to_json(const RunReport& r) { return ersa::fields::JsonWriter::write(r); }

RunReport run_report_from_json(const nlohmann::json& j) { return ersa::fields::JsonReader::read<RunReport>(j); }

std::string trace_to_jsonl(const ersa::Program& program, const ersa::RunResult& run) {
  std::string out;
  for (const auto& r : run.trace) {
    nlohmann::json j;
    j["step"] = r.step;
    j["t"] = round_to(r.t, 1e-3);
    j["from"] = program.valid_state(r.from) ? program.states()[r.from].name : std::to_string(r.from);
    j["to"] = program.valid_state(r.to) ? program.states()[r.to].name : std::to_string(r.to);
    j["transition"] = r.transition;
    j["input"] = program.describe_input(r.input);
    j["update"] = std::string(ersa::to_string(r.update));
    j["target"] = pose_json(r.target.X_world_tcp);
    j["target"]["tool"] = std::string(ersa::to_string(r.target.tool));
    if (r.X_world_object) j["object_pose"] = pose_json(*r.X_world_object);
    j["moved"] = r.moved;
    j["outcome"] = std::string(ersa::to_string(r.outcome));
    out += j.dump() + "\n";
  }
  nlohmann::json end;
  end["end"] = std::string(ersa::to_string(run.end));
  end["message"] = run.message;
  out += end.dump() + "\n";
  return out;
}

}  // namespace study
