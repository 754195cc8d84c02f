// No allocation in the physics step loop: 1000 steady steps (arm moving between two postures,
// objects resting, controllers, contacts, arrivals) counted by a global operator new and by
// Bullet's own allocation hook (Bullet allocates through btAlignedAlloc -> malloc, not new).
#include <gtest/gtest.h>
#include <LinearMath/btAlignedAllocator.h>

#include <atomic>
#include <cstdlib>

#include "../support/counting_new.hpp"
#include "cell_helpers.hpp"
#include "task/task_run.hpp"
#include "world/stepping.hpp"

using namespace world;
using world::test::Scenario;

namespace {

std::atomic<long> g_bullet_allocations{0};
void* bullet_alloc(size_t n) {
  g_bullet_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(n);
}
void bullet_free(void* p) { std::free(p); }
// Installed before any Bullet object exists (static initialisation of this test binary).
const bool g_hook = (btAlignedAllocSetCustom(bullet_alloc, bullet_free), true);

long allocations() { return ersa::test::allocation_count() + g_bullet_allocations.load(std::memory_order_relaxed); }

// Steps while joint 1 turns by 0.3 rad, counted from 0.2 s into the motion. The trajectory is
// planned outside the counted loop (planning is not a step).
long allocations_while_the_arm_moves(World& w, int steps) {
  const Vector7d qa = w.q();
  Vector7d qb = qa;
  qb[0] += 0.3;
  const Vector7d v = 0.5 * w.robot_model().velocity_limits();
  const JointTrajectory ab = JointTrajectory::plan(qa, qb, v, w.arm().config().a_max, 0.5);
  w.arm().follow(ab);
  w.step_for(0.2);
  const long before = allocations();
  for (int i = 0; i < steps; ++i) w.step();
  return allocations() - before;
}

long allocations_in_steady_steps(Scenario s, int steps) {
  s.arrivals.sequence.clear();
  auto wr = World::create(s);
  if (!wr) throw std::runtime_error(wr.error().message);
  World& w = **wr;
  for (int k : {0, 1, 2}) task::place_on_mark(w, s.fixture("crosses"), k);  // cubes resting on three crosses
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.50, 0.05, 0.0305);
  w.spawn_object("dip", X);
  w.step_for(0.5);  // settle; Bullet builds its pairs and manifolds here
  return allocations_while_the_arm_moves(w, steps);
}

}  // namespace

TEST(WorldAllocation, CounterSeesAllocations) {
  const long before = ersa::test::allocation_count();
  auto* p = new std::vector<int>(10);
  delete p;
  EXPECT_GE(ersa::test::allocation_count() - before, 2);  // the vector and its buffer
  ASSERT_TRUE(g_hook);
  const long b0 = g_bullet_allocations.load();
  void* q = btAlignedAlloc(64, 16);
  btAlignedFree(q);
  EXPECT_EQ(g_bullet_allocations.load() - b0, 1);
}

TEST(WorldAllocation, NoneInThousandSteadySteps) {  // the shipped settings
  EXPECT_EQ(allocations_in_steady_steps(world::test::study_scenario(), 1000), 0);
}

TEST(WorldAllocation, NoneInThousandSteadyStepsWithTheReferenceStepping) {
  Scenario s = world::test::study_scenario();
  world::use_reference_stepping(s.physics);
  EXPECT_EQ(allocations_in_steady_steps(s, 1000), 0);
}

TEST(WorldAllocation, NoneInThousandSteadyStepsWithQuietSettings) {
  Scenario s = world::test::study_scenario();
  s.physics.object_sleeping = true;
  s.physics.skip_quiet = true;
  EXPECT_EQ(allocations_in_steady_steps(s, 1000), 0);
}

TEST(WorldAllocation, NoneInThousandSteadyStepsWithSolverEffortSettings) {
  Scenario s = world::test::study_scenario();
  s.physics.object_sleeping = true;
  s.physics.skip_quiet = true;
  s.physics.solver_residual = 1e-10;
  s.physics.free_solver_iterations = 10;
  EXPECT_EQ(allocations_in_steady_steps(s, 1000), 0);
  s.physics.free_step_factor = 2;
  EXPECT_EQ(allocations_in_steady_steps(s, 1000), 0);
}

// Carrying a locked grasp (physics.grasp_lock): the lock is made once, when the grasp has settled;
// the steps that carry it (the hand's constraint, the two pad contacts it reports) allocate nothing.
TEST(WorldAllocation, NoneInThousandStepsCarryingALockedGrasp) {
  Scenario s = world::test::study_scenario();
  s.physics.grasp_lock = true;
  s.arrivals.sequence.clear();
  auto wr = World::create(s);
  ASSERT_TRUE(wr) << wr.error().message;
  World& w = **wr;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.50, 0.05, 0.0305);
  const int id = w.spawn_object("dip", X);
  w.step_for(0.3);
  ASSERT_TRUE(world::test::pick(w, id));
  ASSERT_EQ(w.grasp_locked_object(), id);
  EXPECT_EQ(allocations_while_the_arm_moves(w, 1000), 0);
  EXPECT_EQ(w.grasp_locked_object(), id) << "carried locked throughout";
}
