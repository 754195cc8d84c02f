// Arrivals and the attendant: objects appear in the schedule's order when the rectangle is
// clear; a dip object put back is taken away; a placed object stays; random mode is seeded. They
// run through the world's after-step rule that a TaskRun installs, and stop when it goes.
#include <gtest/gtest.h>

#include "cell_helpers.hpp"
#include "task/task_run.hpp"

using namespace world;
using namespace world::test;
using task::ArrivalEvent;
using task::ArrivalsConfig;
using task::Arrivals;
using task::TaskRun;

TEST(Arrivals, ScheduleFromSeedIsInsideTheRectangle) {
  Scenario s = study_scenario();
  s.arrivals.mode = ArrivalsConfig::Mode::Random;
  s.arrivals.count = 50;
  Arrivals a(s), b(s);
  ASSERT_EQ(a.schedule().size(), 50u);
  int dips = 0;
  for (std::size_t i = 0; i < 50; ++i) {
    const auto& p = a.schedule()[i];
    EXPECT_EQ(p.class_name, b.schedule()[i].class_name);
    EXPECT_EQ(p.x, b.schedule()[i].x);
    EXPECT_LE(std::abs(p.x - 0.50), s.arrivals.position_range[0]);
    EXPECT_LE(std::abs(p.y - 0.05), s.arrivals.position_range[1]);
    EXPECT_GE(p.yaw, s.arrivals.yaw_range[0]);
    EXPECT_LE(p.yaw, s.arrivals.yaw_range[1]);
    dips += p.class_name == "dip";
  }
  EXPECT_GT(dips, 10);
  EXPECT_LT(dips, 40);
  s.arrivals.seed = 2;
  Arrivals c(s);
  EXPECT_NE(c.schedule()[0].x, a.schedule()[0].x);
}

TEST(Arrivals, AttendantRule) {
  Scenario s = study_scenario();
  s.arrivals.sequence = {"dip", "place", "dip"};
  s.fixture("crosses").occupied = {0};
  auto wr = World::create(s);
  ASSERT_TRUE(wr) << wr.error().message;
  World& w = **wr;
  TaskRun task(w, s);
  const Arrivals& arrivals = task.arrivals();
  EXPECT_EQ(w.object_count(), 1u);  // the occupied cross
  w.step_for(0.45);
  EXPECT_EQ(arrivals.arrived(), 0u);
  w.step_for(0.1);
  ASSERT_EQ(arrivals.arrived(), 1u);  // first arrival at first_delay = 0.5 s
  ASSERT_EQ(arrivals.events().size(), 1u);
  EXPECT_NEAR(arrivals.events()[0].t, 0.5, 1e-9);
  const int dip = arrivals.events()[0].object_id;
  w.step_for(2.0);
  EXPECT_EQ(arrivals.arrived(), 1u) << "no second object while the first one lies there";

  // Pick it, put it back where it was, let go: the attendant removes it, the next one comes.
  const Eigen::Vector3d p0 = w.object(dip)->X_world_object.translation();
  ASSERT_TRUE(pick(w, dip, 0.15));
  EXPECT_EQ(arrivals.arrived(), 1u);
  ASSERT_TRUE(put_down(w, p0.x(), p0.y(), 0.20));
  w.step_for(0.5);
  EXPECT_FALSE(w.object(dip).has_value()) << "the returned dip object is taken away";
  bool removed = false;
  for (const auto& e : arrivals.events())
    removed |= e.kind == ArrivalEvent::Kind::Removed && e.object_id == dip;
  EXPECT_TRUE(removed);
  EXPECT_EQ(arrivals.arrived(), 1u) << "not under the gripper";
  ASSERT_EQ(go(w, down({0.40, -0.15, 0.25})).status, MoveStatus::Reached);  // out of the way
  w.step_for(1.2);
  ASSERT_EQ(arrivals.arrived(), 2u) << "the next object arrives after the delay";
  const int place = arrivals.events().back().object_id;
  EXPECT_EQ(w.object(place)->class_name, "place");

  // Place it on the first free cross (index 1): it stays, and the third object arrives.
  ASSERT_TRUE(pick(w, place, 0.15));
  ASSERT_TRUE(put_down(w, s.fixture("crosses").positions[1][0], s.fixture("crosses").positions[1][1], 0.20));
  w.step_for(1.5);
  ASSERT_TRUE(w.object(place).has_value()) << "a placed object stays";
  const Eigen::Vector3d pc = w.object(place)->X_world_object.translation();
  EXPECT_LT(std::hypot(pc.x() - s.fixture("crosses").positions[1][0], pc.y() - s.fixture("crosses").positions[1][1]), 0.005) << pc.transpose();
  EXPECT_EQ(arrivals.arrived(), 3u);
  EXPECT_EQ(w.object_count(), 3u);  // cross 0, cross 1, the new dip object
}

// A dip object the researcher puts in the rectangle (not from the schedule) is attended like an
// arrival: carried away, it keeps the rectangle reserved (no arrival lands where it will be put
// back); put back, it is taken away and the schedule goes on.
TEST(Arrivals, AnObjectPutInByHandIsAttendedLikeAnArrival) {
  Scenario s = study_scenario();
  s.arrivals.sequence = {"place"};
  s.arrivals.first_delay = 1e6;  // nothing from the schedule until the handed object is back
  auto wr = World::create(s);
  ASSERT_TRUE(wr) << wr.error().message;
  World& w = **wr;
  TaskRun task(w, s);
  Arrivals& arrivals = task.arrivals();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.50, 0.05, 0.5 * s.find_class("dip")->height() + 0.0005);
  const int id = w.spawn_object("dip", X);
  EXPECT_FALSE(arrivals.attend(w, id + 100)) << "no such object";
  ASSERT_TRUE(arrivals.attend(w, id));
  ASSERT_TRUE(arrivals.attend(w, id)) << "attending twice is one object";
  w.step_for(0.5);
  const Eigen::Vector3d p0 = w.object(id)->X_world_object.translation();
  ASSERT_TRUE(pick(w, id, 0.15));
  EXPECT_FALSE(arrivals.rectangle_clear()) << "reserved while the object is carried";
  ASSERT_TRUE(put_down(w, p0.x(), p0.y(), 0.20));
  w.step_for(0.5);
  EXPECT_FALSE(w.object(id).has_value()) << "the handed dip object, put back, is taken away like an arrival";
  EXPECT_EQ(arrivals.arrived(), 0u) << "attending does not advance the schedule";
}

// Without a TaskRun the world only simulates: nothing arrives. With one, the objects come as
// scheduled; once it is gone, the world steps on without them.
TEST(Arrivals, RunOnlyWhileATaskRunIsInstalled) {
  Scenario s = study_scenario();
  s.arrivals.sequence = {"place", "dip"};
  {
    auto wr = World::create(s);
    ASSERT_TRUE(wr) << wr.error().message;
    (*wr)->step_for(1.0);
    EXPECT_EQ((*wr)->object_count(), 0u) << "a bare world has no arrivals";
  }
  auto wr = World::create(s);
  ASSERT_TRUE(wr) << wr.error().message;
  World& w = **wr;
  {
    TaskRun task(w, s);
    w.step_for(0.45);
    EXPECT_EQ(task.arrivals().arrived(), 0u);
    w.step_for(0.1);
    ASSERT_EQ(task.arrivals().arrived(), 1u);
    ASSERT_EQ(w.object_count(), 1u);
  }
  ASSERT_TRUE(w.remove_object(w.objects().front().id));  // the rectangle is clear: a TaskRun would bring the next
  w.step_for(2.0);
  EXPECT_EQ(w.object_count(), 0u) << "no arrival after the TaskRun is gone";
}
