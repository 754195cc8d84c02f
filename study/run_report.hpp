// result.json: what one run of a program in the cell (ersa run, Score in ersa train) reports.
// Written by study/result_json.cpp through these declarations and read back by the batch runner
// (study/batch/score.cpp) with the same ones; docs/schemas/result.schema.json is generated from
// them (`ersa config --schema result`). docs/running.md says what each field means.
#pragma once

#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "ersa/fields.hpp"
#include "study/pacu.hpp"
#include "study/task_checker.hpp"
#include "world/physics_faults.hpp"
#include "world/scenario.hpp"

namespace study {


struct QuaternionReport {
  double w = 1, x = 0, y = 0, z = 0;
  template <class V>
  void describe(V& v) {
    v("w", w, {.min = -1, .max = 1, .required = true});
    v("x", x, {.min = -1, .max = 1, .required = true});
    v("y", y, {.min = -1, .max = 1, .required = true});
    v("z", z, {.min = -1, .max = 1, .required = true});
  }
};

struct PoseReport {
  std::array<double, 3> position{};
  QuaternionReport orientation;
  template <class V>
  void describe(V& v) {
    v("position", position, {.unit = "m", .required = true, .doc = "in the world frame"});
    v("orientation", orientation, {.required = true, .doc = "unit quaternion, world frame"});
  }
};

struct ObjectErrorsReport {
  std::optional<double> position_mm, rotation_deg;  // absent: not applicable (never put down)
  template <class V>
  void describe(V& v) {
    v("position_mm", position_mm, {.unit = "mm", .min = 0, .doc = "dip: 3-D distance to the pickup pose; place: xy distance to the expected cross"});
    v("rotation_deg", rotation_deg, {.unit = "deg", .min = 0, .doc = "dip: to the pickup pose (symmetry-aware); place: tilt"});
  }
};

struct ObjectReport {
  int arrival = -1, id = -1;
  std::string class_name;
  std::string role;
  Outcome outcome = Outcome::NotArrived;
  std::string detail;
  ObjectErrorsReport errors;
  bool grasped = false, released = false, upright = false, at_rest = false, counted = true, touching_robot = false;
  std::string rests_on;
  std::optional<bool> dipped;
  std::optional<double> dip_depth_mm;
  std::optional<int> expected_cross;
  std::optional<PoseReport> pickup_pose, final_pose;

  template <class V>
  void describe(V& v) {
    v("arrival", arrival, {.min = -1, .required = true, .doc = "index in the schedule"});
    v("id", id, {.min = -1, .doc = "world object id (-1: never arrived)"});
    v("class", class_name, {.required = true, .doc = "object class of the scenario"});
    v("role", role, {.doc = "the role of its class (scenario `roles`): what the task asks for it"});
    v("outcome", outcome, {.required = true, .doc = "the task checker's verdict (docs/scoring.md)"});
    v("detail", detail, {.doc = "why, in words"});
    v("errors", errors, {.doc = "pose errors at the end"});
    v("grasped", grasped, {.doc = "the gripper held it at some point"});
    v("released", released, {.doc = "the gripper let it go"});
    v("upright", upright, {.doc = "upright at the end"});
    v("at_rest", at_rest, {.doc = "at rest at the end"});
    v("counted", counted, {.doc = "false for no_free_cross: neither for nor against the program"});
    v("touching_robot", touching_robot, {.doc = "in contact with the robot at the end"});
    v("rests_on", rests_on, {.doc = "at the end: table, container, object, floor, none"});
    v("dipped", dipped, {.doc = "dip_and_return roles: went deep enough into the container"});
    v("dip_depth_mm", dip_depth_mm, {.unit = "mm", .doc = "dip_and_return roles: deepest bottom below the rim while inside the footprint and held"});
    v("expected_cross", expected_cross, {.min = -1, .doc = "place_on_first_free roles: first free mark at release, in the fixture's order (0 = the study's rightmost cross)"});
    v("pickup_pose", pickup_pose, {.doc = "where it was grasped"});
    v("final_pose", final_pose, {.doc = "where it ended"});
  }
};

struct PacuReport {
  int level = 0;
  ProgramQuality program = ProgramQuality::None;
  int hints = 0, self_corrections = 0;
  std::string note, assumption;
  template <class V>
  void describe(V& v) {
    v("level", level, {.min = 0, .max = 5, .required = true, .doc = "PAC-U-style level (the project's rubric)"});
    v("program", program, {.required = true, .doc = "program quality on this schedule"});
    v("hints", hints, {.min = 0, .doc = "hints behind the program (0 without a programming session)"});
    v("self_corrections", self_corrections, {.min = 0, .doc = "self-corrections (UNDOs) behind the program"});
    v("note", note, {.doc = "where hints and self-corrections came from"});
    v("assumption", assumption, {.doc = "the rubric's label: this project's own rubric, not the paper's"});
  }
};

struct MediaReport {
  bool available = false;
  std::string directory;
  int count = 0;
  std::optional<double> rate_hz;
  template <class V>
  void describe(V& v) {
    v("available", available, {.doc = "the images were written"});
    v("directory", directory, {.doc = "relative to result.json"});
    v("count", count, {.min = 0, .doc = "images written"});
    v("rate_hz", rate_hz, {.unit = "Hz", .min = 0, .min_open = true, .doc = "frames per simulated second"});
  }
};

struct VideoReport {
  std::string file, cameras;
  int frames = 0, width = 0, height = 0;
  double fps = 0;
  template <class V>
  void describe(V& v) {
    v("file", file, {.required = true, .doc = "the MP4, relative to result.json"});
    v("cameras", cameras, {.doc = "study, or study+wrist (the wrist camera on the right)"});
    v("frames", frames, {.min = 0, .doc = "frames written"});
    v("width", width, {.unit = "px", .min = 0, .doc = "frame width"});
    v("height", height, {.unit = "px", .min = 0, .doc = "frame height"});
    v("fps", fps, {.unit = "Hz", .min = 0, .doc = "frames per second of video = per simulated second"});
  }
};

struct DiagnosticReport {
  std::string code, severity, message;
  template <class V>
  void describe(V& v) {
    v("code", code, {.required = true, .doc = "validator code (docs/semantics.md)"});
    v("severity", severity, {.required = true, .doc = "error or warning"});
    v("message", message, {.doc = "in words"});
  }
};

struct RunReport {
  std::string format = "ersa-run-result";
  int version = 1;
  int objects_total = 0, objects_correct = 0, objects_not_counted = 0;
  std::string end_reason, end_message;
  std::optional<std::string> move_outcome, move_message;
  std::vector<world::PhysicsFaultEntry> physics_faults;
  std::string scenario, program, schedule;
  std::uint64_t seed = 0;
  std::string perception;
  double sim_time = 0;
  std::uint64_t physics_steps = 0, transitions_fired = 0;
  std::string final_state_hash;
  std::vector<ObjectReport> objects;
  PacuReport pacu;
  nlohmann::json image_check;  // study/cell_views.hpp top_camera_check: its own keys
  std::optional<MediaReport> keyframes, frames;
  std::optional<VideoReport> video;
  std::optional<std::vector<DiagnosticReport>> validator;

  template <class V>
  void describe(V& v) {
    v("format", format, {.required = true, .doc = "always ersa-run-result"});
    v("version", version, {.min = 1, .max = 1, .required = true, .doc = "format version"});
    v("objects_total", objects_total, {.min = 0, .required = true, .doc = "scheduled objects that count (all but no_free_cross)"});
    v("objects_correct", objects_correct, {.min = 0, .required = true, .doc = "of them, handled correctly"});
    v("objects_not_counted", objects_not_counted, {.min = 0, .doc = "no_free_cross objects"});
    v("end_reason", end_reason, {.required = true, .doc = "final, idle, stuck, program_error, move_failed, time_limit, step_limit, physics_fault"});
    v("end_message", end_message, {.doc = "why the run ended, in words"});
    v("move_outcome", move_outcome, {.doc = "move_failed: how the last move ended"});
    v("move_message", move_message, {.doc = "move_failed: in words"});
    v("physics_faults", physics_faults, {.doc = "physics faults of the run's world, one entry per kind (docs/physics.md#physics-faults)"});
    v("scenario", scenario, {.doc = "the scenario run, relative to result.json (the copy in the output folder)"});
    v("program", program, {.doc = "the program run, relative to result.json (the copy in the output folder)"});
    v("schedule", schedule, {.doc = "schedule file, --arrivals list or 'scenario'"});
    v("seed", seed, {.doc = "the scenario's random seed"});
    v("perception", perception, {.doc = "ground_truth or wrist_camera"});
    v("sim_time", sim_time, {.unit = "s", .min = 0, .doc = "simulated time of the run"});
    v("physics_steps", physics_steps, {.doc = "physics steps taken"});
    v("transitions_fired", transitions_fired, {.doc = "transitions the interpreter fired"});
    v("final_state_hash", final_state_hash, {.doc = "the World's state hash at the end (hex)"});
    v("objects", objects, {.doc = "per scheduled object"});
    v("pacu", pacu, {.required = true, .doc = "the PAC-U-style score"});
    v("image_check", image_check, {.doc = "top-camera cross-check of the final state (rendered without the robot)"});
    v("keyframes", keyframes, {.doc = "study-camera images after each fired transition"});
    v("frames", frames, {.doc = "with --frames: the study camera at a fixed rate (PNG files)"});
    v("video", video, {.doc = "with --video: an MP4 of the study camera (and the wrist camera)"});
    v("validator", validator, {.doc = "the validator's diagnostics of the program"});
  }
};

}  // namespace study
