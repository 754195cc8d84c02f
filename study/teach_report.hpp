// teach.json: what a teaching session (ersa teach) or a replayed one (ersa program) reports.
// Written by headless/cmd_teach.cpp and cmd_program.cpp, read by the batch runner, both through
// these declarations; its schema (docs/schemas/teach.schema.json) is generated from them.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "ersa/fields.hpp"
#include "world/physics_faults.hpp"

namespace study {

struct TeachReport {
  std::string source = "simulated";  // simulated (ersa teach) | replay (ersa program)
  std::string session;               // replay: the session log
  std::string profile;               // simulated: the profile's name
  std::optional<std::uint64_t> seed;
  double teach_time_s = 0;
  // Unknown (absent) for a replayed log without intent annotations, never a made-up 0.
  std::optional<int> hints, undos;
  std::optional<std::map<std::string, int>> errors;       // by type: forgot_save, wrong_link, ...
  std::map<std::string, int> error_opportunities;         // how often each type could have happened
  std::map<std::string, int> errors_unnoticed;            // left in the program
  std::optional<std::map<std::string, int>> hints_by_kind;  // the researcher's diagnosis kinds
  std::optional<int> repairs, test_runs;  // simulated: undo-back repairs; test runs after teaching
  std::optional<bool> finished;       // every case taught (simulated)
  std::string outcome;                // simulated: completed | gave_up | time_limit
  std::string gave_up;                // why the participant gave up
  std::optional<bool> annotated;      // replay: the log has intent annotations
  int commands_applied = 0, gestures_performed = 0, buttons = 0, runs = 0, keyframes = 0;
  std::optional<int> states, transitions;
  std::string final_run_end;
  std::vector<world::PhysicsFaultEntry> physics_faults;  // of the whole session's world
  double wall_time_s = 0;
  std::vector<std::string> notes;
  nlohmann::json gestures;   // the gesture audit (session_audit.hpp), when annotated
  nlohmann::json reference;  // comparison with the reference program, when there is one

  template <class V>
  void describe(V& v) {
    v("source", source, {.doc = "simulated (ersa teach) or replay (ersa program)"});
    v("session", session, {.doc = "replay: the session log"});
    v("profile", profile, {.doc = "the participant's profile"});
    v("seed", seed, {.doc = "session seed"});
    v("teach_time_s", teach_time_s, {.unit = "s", .min = 0, .doc = "simulated time of the whole session"});
    v("hints", hints, {.min = 0, .doc = "hints asked of the researcher (absent: unknown)"});
    v("undos", undos, {.min = 0, .doc = "UNDO presses"});
    v("errors", errors, {.min = 0, .doc = "teaching errors by type (absent: unknown)"});
    v("error_opportunities", error_opportunities, {.min = 0, .doc = "how often each error type could have happened"});
    v("errors_unnoticed", errors_unnoticed, {.min = 0, .doc = "errors left in the program"});
    v("hints_by_kind", hints_by_kind, {.min = 0, .doc = "hints by the kind of the researcher's diagnosis: next_action, missing_case, missing_save, wrong_link, missing_branch, wrong_command, extra, correct (docs/operator.md)"});
    v("repairs", repairs, {.min = 0, .doc = "repairs: undo back and re-teach, after a failed test run or a hint that points at an earlier error"});
    v("test_runs", test_runs, {.min = 0, .doc = "test runs after teaching (the first and one after each repair)"});
    v("finished", finished, {.doc = "every case taught (false: gave up on a step or timed out)"});
    v("outcome", outcome, {.doc = "simulated: completed (every case taught; the test run passed, was not noticed failing, or is not done), gave_up (a step after max_attempts, a case never reached, or the test run still failing after max_repairs) or time_limit"});
    v("gave_up", gave_up, {.doc = "outcome gave_up: why"});
    v("annotated", annotated, {.doc = "replay: the log has intent annotations"});
    v("commands_applied", commands_applied, {.min = 0, .doc = "programming commands applied"});
    v("gestures_performed", gestures_performed, {.min = 0, .doc = "gestures the participant made"});
    v("buttons", buttons, {.min = 0, .doc = "button presses"});
    v("runs", runs, {.min = 0, .doc = "RUN presses"});
    v("keyframes", keyframes, {.min = 0, .doc = "study-camera keyframes written"});
    v("states", states, {.min = 0, .doc = "states of the taught program"});
    v("transitions", transitions, {.min = 0, .doc = "transitions of the taught program"});
    v("final_run_end", final_run_end, {.doc = "how the test run after teaching ended"});
    v("physics_faults", physics_faults, {.doc = "physics faults of the session's world, one entry per kind (docs/physics.md#physics-faults)"});
    v("wall_time_s", wall_time_s, {.unit = "s", .min = 0, .doc = "wall-clock time of the session"});
    v("notes", notes, {.doc = "what happened, in words"});
    v("gestures", gestures, {.doc = "gesture audit: intended vs recognized (docs/operator.md)"});
    v("reference", reference, {.doc = "comparison with the reference program"});
  }
};

}  // namespace study
