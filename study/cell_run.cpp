#include "study/cell_run.hpp"

#include "study/ground_truth_perception.hpp"
#include "task/task_run.hpp"
#include "world/world.hpp"

namespace study {

PerceptionFactory ground_truth_perception_factory() {
  return [](world::World& w) -> std::unique_ptr<ersa::PerceptionPort> { return std::make_unique<GroundTruthPerception>(w); };
}

ersa::Expected<CellRunOutput> run_in_cell(const task::Scenario& scenario, const ersa::Program& program,
                                          const PerceptionFactory& perception, const CellRunConfig& cfg,
                                          std::unique_ptr<world::World>* keep_world) {
  auto created = world::World::create(scenario);
  if (!created) return ersa::make_error(created.error().message);
  std::unique_ptr<world::World> w = std::move(*created);
  task::TaskRun task_run(*w, scenario);
  TaskChecker checker(task_run.scenario(), task_run.arrivals(), cfg.checker);
  world::CellRobotPort robot(*w, cfg.robot);
  robot.set_step_observer([&](const world::World& ww) {
    checker.observe(ww);
    if (cfg.on_physics_step) cfg.on_physics_step(ww);
  });
  std::unique_ptr<ersa::PerceptionPort> eyes = perception(*w);

  ersa::RunOptions opt;
  opt.idle_timeout = cfg.idle_timeout;
  opt.perceive_interval = cfg.perceive_interval;
  opt.time_limit = cfg.time_limit;
  opt.max_steps = cfg.max_steps;
  // p_a starts as the measured pose (docs/semantics.md).
  ersa::ExecutionState state = ersa::make_execution_state(program, robot.current_pose());
  CellRunOutput out;
  out.run = ersa::run(program, state, robot, *eyes, opt, [&](const ersa::StepRecord& r) {
    if (cfg.on_transition) cfg.on_transition(r, *w, task_run.arrivals());
  });
  if (out.run.end == ersa::RunEnd::MoveFailed && !out.run.trace.empty()) {
    out.last_move = out.run.trace.back().outcome;
    out.last_move_message = robot.last_move().message;
  }
  robot.wait(cfg.settle_time);
  out.report = checker.finish(*w, out.run.end, out.last_move);
  out.sim_time = w->time();
  out.physics_steps = w->step_count();
  out.arrival_events = task_run.arrivals().events();
  out.final_state_hash = w->state_hash();
  out.physics_faults = w->fault_report();
  if (keep_world) *keep_world = std::move(w);
  return out;
}

}  // namespace study
