// Physics faults (docs/physics.md#physics-faults): each kind provoked on purpose is
// counted with its step and bodies, the fatal ones end a run as physics_fault, and the study cell
// as shipped raises none.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "cell_helpers.hpp"
#include "ersa/interpreter.hpp"
#include "ersa/program_json.hpp"
#include "world/cell_robot_port.hpp"

using namespace world;
using world::test::Scenario;

namespace {

std::unique_ptr<World> make_world(Scenario s) {
  s.arrivals.sequence.clear();
  auto w = World::create(s);
  if (!w) throw std::runtime_error(w.error().message);
  return std::move(*w);
}

Eigen::Isometry3d at(double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

// A one-transition program: a relative move of nothing from `a` to the final state `b`.
ersa::Program tiny_program() {
  auto p = ersa::parse_program_json(R"({"format":"ersa-program","version":1,"variables":0,"initial_state":"a",
    "states":[{"name":"a"},{"name":"b"}],"transitions":[{"from":"a","to":"b","input":"epsilon","update":{"kind":"relative",
    "pose":{"position":[0,0,0],"orientation":{"w":1,"x":0,"y":0,"z":0},"tool":"open"}}}]})");
  if (!p) throw std::runtime_error(p.error().message);
  return *p;
}

}  // namespace

TEST(PhysicsFaults, NoneInTheStudyCell) {
  Scenario s = test::study_scenario();
  s.fixture("crosses").occupied = {0, 1, 2};
  auto w = make_world(s);
  w->spawn_object("dip", at(0.50, 0.05, 0.0305));
  w->step_for(2.0);
  EXPECT_EQ(w->faults().total(), 0) << w->describe_fault(PhysicsFaultKind::Penetration);
  EXPECT_FALSE(w->faulted());
  EXPECT_TRUE(w->fault_report().empty());
}

TEST(PhysicsFaults, ObjectsSpawnedInsideEachOther) {
  auto w = make_world(test::study_scenario());
  const int a = w->spawn_object("place", at(0.50, 0.05, 0.0205));
  const int b = w->spawn_object("place", at(0.505, 0.05, 0.0205));
  w->step();
  const auto& r = w->faults()[PhysicsFaultKind::Penetration];
  ASSERT_EQ(r.count, 1);
  EXPECT_EQ(r.first_step, 1);
  EXPECT_GT(r.value, 0.03);  // 35 mm of two 40 mm cubes 5 mm apart
  const std::string bodies = w->fault_bodies(r);
  EXPECT_NE(bodies.find("object " + std::to_string(a) + " (place)"), std::string::npos) << bodies;
  EXPECT_NE(bodies.find("object " + std::to_string(b) + " (place)"), std::string::npos) << bodies;
  EXPECT_FALSE(w->faulted()) << "penetration is counted, the run goes on";
  const auto report = w->fault_report();
  ASSERT_EQ(report.size(), 1u);
  EXPECT_EQ(report[0].kind, "penetration");
  EXPECT_FALSE(report[0].fatal);
}

TEST(PhysicsFaults, NonFiniteStateIsFatalAndEndsTheRun) {
  auto w = make_world(test::study_scenario());
  const int id = w->spawn_object("dip", at(0.50, 0.05, 0.0305));
  w->step();
  ASSERT_TRUE(w->apply_object_force(id, Eigen::Vector3d(std::numeric_limits<double>::quiet_NaN(), 0, 0)));
  w->step();
  const auto& r = w->faults()[PhysicsFaultKind::NonFinite];
  ASSERT_GE(r.count, 1);
  EXPECT_EQ(r.first_step, 2);
  EXPECT_EQ(r.body_a, BodyKind::Object);
  EXPECT_EQ(r.id_a, id);
  EXPECT_TRUE(w->faulted());

  CellRobotPort port(*w);
  EXPECT_NE(port.fault().find("non_finite at step 2"), std::string::npos) << port.fault();
  const ersa::Program p = tiny_program();
  ersa::ExecutionState st = ersa::make_execution_state(p, port.current_pose());
  struct NoEyes : ersa::PerceptionPort {
    ersa::PerceptionResult perceive() override { return {}; }
  } eyes;
  const ersa::RunResult rr = ersa::run(p, st, port, eyes);
  EXPECT_EQ(rr.end, ersa::RunEnd::PhysicsFault);
  EXPECT_EQ(ersa::to_string(rr.end), "physics_fault");
  EXPECT_NE(rr.message.find("object " + std::to_string(id) + " (dip)"), std::string::npos) << rr.message;
  const double t = w->time();
  port.wait(1.0);
  EXPECT_EQ(w->time(), t) << "a faulted world is not stepped on";
}

TEST(PhysicsFaults, RunawayEnergyIsFatal) {
  auto w = make_world(test::study_scenario());
  const int id = w->spawn_object("place", at(0.50, 0.05, 0.0205));
  w->step();
  w->apply_object_force(id, Eigen::Vector3d(0, 0, 1e5));  // 0.06 kg: 1.7e6 m/s^2 for a millisecond
  w->step();
  const auto& r = w->faults()[PhysicsFaultKind::Energy];
  ASSERT_EQ(r.count, 1);
  EXPECT_GT(r.value, w->cell().physics.fault_energy);
  EXPECT_EQ(r.id_a, id);
  EXPECT_TRUE(w->faulted());
}

TEST(PhysicsFaults, ObjectBelowTheFloorEscaped) {
  auto w = make_world(test::study_scenario());
  const int id = w->spawn_object("place", at(0.50, 0.05, -5.0));
  w->step();
  const auto& r = w->faults()[PhysicsFaultKind::Escaped];
  ASSERT_EQ(r.count, 1);
  EXPECT_EQ(r.id_a, id);
  EXPECT_NE(w->describe_fault(PhysicsFaultKind::Escaped).find("escaped at step 1"), std::string::npos);
  EXPECT_FALSE(w->faulted());
}

TEST(PhysicsFaults, ContactsBeyondTheBufferAreCounted) {
  auto w = make_world(test::study_scenario());
  // 300 objects overlapping the gripper: more robot contact pairs than the buffer holds.
  const Eigen::Vector3d p = w->X_world_flange().translation();
  for (int i = 0; i < 300; ++i) w->spawn_object("place", at(p.x() + 0.0001 * i, p.y(), p.z() - 0.03));
  w->step();
  EXPECT_EQ(w->contacts().size(), kContactBuffer);
  const auto& r = w->faults()[PhysicsFaultKind::ContactOverflow];
  ASSERT_EQ(r.count, 1);
  EXPECT_GT(r.value, double(kContactBuffer));
}

TEST(PhysicsFaults, InitialConfigurationBeyondTheJointLimitsIsRefused) {
  Scenario s = test::study_scenario();
  s.robot.initial_q[1] = 2.5;  // the LWR's joint 2 stops at 2.09 rad
  auto w = World::create(s);
  ASSERT_FALSE(w);
  EXPECT_NE(w.error().message.find("robot.initial_q[1]: 2.5 rad lies outside the joint limits"), std::string::npos) << w.error().message;
}
