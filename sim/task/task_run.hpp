// The task running in one World: its set-up (the objects on occupied marks), its arrival schedule
// and attendant (arrivals.hpp), installed as
// the world's after-step rule (World::add_after_step), so that they run after every step however
// the world is stepped (the guiding driver, the robot port, the training pacer). The cell loops
// that build a World for a task (teach, program replay, train, run) build a TaskRun beside it,
// right after the world and before its first step; it takes its rule off again when it goes, and
// must not outlive the world.
#pragma once

#include "task/arrivals.hpp"
#include "task/scenario.hpp"

namespace world {
class World;
}

namespace task {

class TaskRun {
 public:
  // Copies the scenario (the world's cell must be the scenario's) and places the objects of its
  // occupied marks.
  TaskRun(world::World& w, const Scenario& scenario);
  ~TaskRun();
  TaskRun(const TaskRun&) = delete;
  TaskRun& operator=(const TaskRun&) = delete;

  const Scenario& scenario() const { return scenario_; }
  const Arrivals& arrivals() const { return arrivals_; }
  Arrivals& arrivals() { return arrivals_; }

 private:
  world::World& world_;
  Scenario scenario_;
  Arrivals arrivals_;
  int rule_ = -1;  // World::add_after_step's handle
};

// An object of the marks fixture's occupied_class resting on its mark k, as an occupied mark has
// at the start (the researcher's set-up); returns its id. Throws std::runtime_error for a mark or
// class the fixture does not have.
int place_on_mark(world::World& w, const world::FixtureConfig& marks, int k);

}  // namespace task
