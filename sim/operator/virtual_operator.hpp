// The virtual operator (docs/operator.md): one simulated participant who teaches a scenario's
// task by guiding the physical arm with the hand, making gestures and pressing buttons, following
// a teaching plan with the behaviour of a profile (speed, precision, errors, recovery, hints).
// Everything random comes from the session seed. The engine sees only joint states and buttons.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "ersa/expected.hpp"
#include "ersa/program.hpp"
#include "ersa/program_history.hpp"
#include "ersa/programmer.hpp"
#include "operator/plan.hpp"
#include "operator/program_compare.hpp"
#include "operator/profile.hpp"
#include "operator/session_settings.hpp"
#include "world/physics_faults.hpp"
#include "task/scenario.hpp"

namespace ersa::op {

// Where a teaching session is, for a progress display (called after every button press).
struct TeachProgress {
  double t = 0;            // simulated time (s)
  std::string plan_case;   // the case being taught ("" before the first)
  int commands_applied = 0, hints = 0, undos = 0, test_runs = 0;
};

struct TeachOptions {
  std::uint64_t seed = 1;
  std::string out_dir;             // empty: nothing is written
  std::string scenario_name;       // for the session header
  std::string plan_file;           // for messages (the reachability check names its lines)
  double sample_rate_hz = 200.0;   // joint-state stream
  bool keyframes = true;           // study-camera PNG at each applied command (when out_dir is set)
  double motion_rate_hz = 0.0;     // > 0: out_dir/motion.jsonl at this rate (docs/formats/motion.md; `ersa replay`)
  SessionSettings settings;        // the system being programmed (recognizer, programmer, motion, perception)
  std::function<void(const TeachProgress&)> progress;  // optional; must not touch the session
};

struct TeachStats {
  double teach_time_s = 0;   // simulated time of the whole session
  int hints = 0, undos = 0, commands_applied = 0, buttons = 0, gestures_performed = 0, runs = 0;
  std::map<std::string, int> errors;         // by type: forgot_save, wrong_link, forgot_branch, botched_gesture
  std::map<std::string, int> opportunities;  // how often each error type could have happened
  std::map<std::string, int> unnoticed;      // errors left in the program
  std::map<std::string, int> hints_by_kind;  // the researcher's diagnosis kinds (operator/diagnosis.hpp)
  int repairs = 0;                           // undo back + re-teach (after a failed test run or an undo-back hint)
  int test_runs = 0;                         // test runs after teaching (the first and those after repairs)
  bool finished = true;                      // every case taught (false: gave up on a step or timed out)
  std::string outcome = "completed";         // completed | gave_up | time_limit
  std::string gave_up;                       // why the participant gave up (outcome gave_up)
  std::string final_run_end;                 // end of the test run after teaching
  std::vector<std::string> notes;
  int keyframes = 0;
};

struct TeachResult {
  Program program;
  std::vector<FeedbackEvent> feedback;
  std::vector<ProgramVersion> program_versions;  // the program after each command that changed it
  TeachStats stats;
  double wall_time_s = 0;
  std::vector<world::PhysicsFaultEntry> physics_faults;  // of the session's world
};

Expected<TeachResult> teach(const task::Scenario& scenario, const Plan& plan, const Profile& profile,
                            const TeachOptions& options);

// How a taught program is compared with the plan's reference program (teach.json, the tests and
// the benchmark): 2 cm / 0.15 rad on update poses and on the places of states created by absolute
// moves, modulo the operator's gripper heading (turned by pi, docs/operator.md).
CompareTolerance reference_comparison_tolerance();

// The robot base in the world (scenario robot.base; the session log's joint angles are about it).
Eigen::Isometry3d X_world_base(const task::Scenario& scenario);

// The scenario as the teaching session uses it (the plan's setup applied).
task::Scenario teaching_scenario(const task::Scenario& scenario, const Plan& plan);

}  // namespace ersa::op
