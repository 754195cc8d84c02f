// No allocation in the steps a task's rules run in: the attendant's per-step update (an arrived
// object resting in the rectangle, the next one waiting for it to be cleared) over 1000 steps of
// an arm in motion, counted by a global operator new. The world's own steps: WorldAllocation.*.
#include <gtest/gtest.h>

#include "../support/counting_new.hpp"
#include "cell_helpers.hpp"
#include "task/task_run.hpp"
#include "world/stepping.hpp"

using namespace world;
using world::test::Scenario;

namespace {

long allocations_with_the_attendant(Scenario s, int steps) {
  s.arrivals.sequence = {"dip", "place"};  // the dip object arrives and stays; the cube waits
  s.fixture("crosses").occupied = {0, 1};
  auto wr = World::create(s);
  if (!wr) throw std::runtime_error(wr.error().message);
  World& w = **wr;
  task::TaskRun task(w, s);
  w.step_for(1.5);  // the first arrival at 0.5 s settles
  if (task.arrivals().arrived() != 1) throw std::runtime_error("expected one arrival");
  const Vector7d qa = w.q();
  Vector7d qb = qa;
  qb[0] += 0.3;
  const JointTrajectory ab = JointTrajectory::plan(qa, qb, 0.5 * w.robot_model().velocity_limits(), w.arm().config().a_max, 0.5);
  w.arm().follow(ab);
  w.step_for(0.2);
  const long before = ersa::test::allocation_count();
  for (int i = 0; i < steps; ++i) w.step();
  const long n = ersa::test::allocation_count() - before;
  if (task.arrivals().arrived() != 1) throw std::runtime_error("the cube arrived while the rectangle was occupied");
  return n;
}

}  // namespace

TEST(TaskAllocation, NoneInThousandStepsWithTheAttendant) {
  EXPECT_EQ(allocations_with_the_attendant(world::test::study_scenario(), 1000), 0);
}

TEST(TaskAllocation, NoneInThousandStepsWithTheAttendantAndTheReferenceStepping) {
  Scenario s = world::test::study_scenario();
  world::use_reference_stepping(s.physics);
  EXPECT_EQ(allocations_with_the_attendant(s, 1000), 0);
}
