// One execution of a program in the Bullet cell on a test schedule: the engine's run loop
// (ersa::run) over the World's RobotPort and a PerceptionPort, the task checker watching every
// physics step, and a short settle at the end so objects come to rest before they are judged.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ersa/interpreter.hpp"
#include "study/task_checker.hpp"
#include "task/arrivals.hpp"
#include "world/cell_robot_port.hpp"
#include "world/physics_faults.hpp"
#include "world/scenario.hpp"

namespace world {
class World;
}

namespace study {

using PerceptionFactory = std::function<std::unique_ptr<ersa::PerceptionPort>(world::World&)>;
PerceptionFactory ground_truth_perception_factory();

struct CellRunConfig {
  double time_limit = 900.0;       // s of simulated time for the whole run
  double idle_timeout = 5.0;       // s without a transition -> "idle" (arrivals come every ~1 s)
  double perceive_interval = 0.5;  // s between re-perceptions while waiting
  double settle_time = 1.0;        // s stepped after the run before judging
  int max_steps = 10000;
  world::CellRobotPortConfig robot;
  CheckerConfig checker;

  template <class V>
  void describe(V& v) {
    v("time_limit", time_limit, {.unit = "s", .min = 0, .min_open = true, .max = 1e6, .doc = "simulated time of a whole run"});
    v("idle_timeout", idle_timeout, {.unit = "s", .min = 0, .min_open = true, .max = 1e6, .doc = "time without a transition before the run ends as idle"});
    v("perceive_interval", perceive_interval, {.unit = "s", .min = 0.001, .max = 60, .doc = "time between re-perceptions while waiting"});
    v("settle_time", settle_time, {.unit = "s", .min = 0, .max = 60, .doc = "time stepped after the run before judging"});
    v("max_steps", max_steps, {.min = 1, .max = 10000000, .doc = "transitions before the run ends"});
  }
  // Extra observers: every physics step, and every fired transition (after its move) with the
  // task's arrivals so far.
  std::function<void(const world::World&)> on_physics_step;
  std::function<void(const ersa::StepRecord&, const world::World&, const task::Arrivals&)> on_transition;
};

struct CellRunOutput {
  ersa::RunResult run;
  ersa::MoveOutcome last_move = ersa::MoveOutcome::Reached;  // when run.end == MoveFailed
  std::string last_move_message;
  TaskReport report;
  double sim_time = 0.0;  // s at the end (after settling)
  std::int64_t physics_steps = 0;
  std::vector<task::ArrivalEvent> arrival_events;
  std::uint64_t final_state_hash = 0;
  std::vector<world::PhysicsFaultEntry> physics_faults;  // one entry per kind that occurred
};

// Builds the World from the scenario with its task (task::TaskRun) and runs. Errors: the world
// could not be built.
ersa::Expected<CellRunOutput> run_in_cell(const task::Scenario& scenario, const ersa::Program& program,
                                          const PerceptionFactory& perception, const CellRunConfig& config = {},
                                          std::unique_ptr<world::World>* keep_world = nullptr);

}  // namespace study
