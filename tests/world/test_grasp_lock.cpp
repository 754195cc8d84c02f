// The grasp lock (PhysicsConfig::grasp_lock, docs/physics.md#grasp-lock): a settled grasp that
// touches nothing else is held by one fixed constraint instead of the pads' contacts. Checked
// against the pads' contacts as the oracle (the same pick, carry and set-down with the lock off),
// and for each way a lock must end: something else touching the object, a load the pads' friction
// could not be trusted with, the gripper opening.
#include <gtest/gtest.h>

#include "cell_helpers.hpp"

using namespace world;
using namespace world::test;

namespace {

Scenario lock_scenario(bool lock) {
  Scenario s = study_scenario();
  s.arrivals.sequence.clear();
  s.fixture("crosses").occupied.clear();
  s.physics.grasp_lock = lock;
  return s;
}

std::unique_ptr<World> make_world(const Scenario& s) {
  auto w = World::create(s);
  if (!w) throw std::runtime_error(w.error().message);
  return std::move(*w);
}

int spawn_resting(World& w, const std::string& cls_name, double x, double y) {
  const auto* cls = w.cell().find_class(cls_name);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, 0.5 * cls->height() + 0.0005);
  const int id = w.spawn_object(cls_name, X);
  w.step_for(0.3);
  return id;
}

Eigen::Isometry3d tcp_object(const World& w, int id) { return w.X_world_tcp().inverse() * w.object(id)->X_world_object; }

}  // namespace

class GraspLock : public ::testing::TestWithParam<std::string> {};

// Picked and carried: locked by the end of the lift, the object keeps its place in the hand to a
// tenth of a millimetre through a carry and a dip-like stroke, and the world reports the grasp as
// before (held_object, two pad contacts at the grip force).
TEST_P(GraspLock, ASettledGraspIsLockedAndTheObjectRidesWithTheHand) {
  auto w = make_world(lock_scenario(true));
  const int id = spawn_resting(*w, GetParam(), 0.50, 0.05);
  ASSERT_TRUE(pick(*w, id)) << "not held after the pick";
  EXPECT_EQ(w->grasp_locked_object(), id) << "a settled grasp in free space is locked";
  EXPECT_EQ(w->held_object(), id);
  int pads = 0;
  for (const auto& c : w->contacts())
    if (c.other == BodyKind::Object && c.object_id == id && c.pad) ++pads;
  EXPECT_EQ(pads, 2);
  const Eigen::Isometry3d held0 = tcp_object(*w, id);
  double worst = 0;
  const Eigen::Vector3d stops[] = {{0.40, -0.20, 0.30}, {0.40, -0.20, 0.15}, {0.40, -0.20, 0.30}, {0.55, 0.15, 0.25}};
  for (const auto& p : stops) {
    ASSERT_EQ(go(*w, down(p), 0.5).status, MoveStatus::Reached);
    worst = std::max(worst, (tcp_object(*w, id).translation() - held0.translation()).norm());
    ASSERT_EQ(w->held_object(), id);
  }
  RecordProperty("locked_slip_mm", std::to_string(worst * 1e3));
  EXPECT_LT(worst, 1e-4);
  EXPECT_EQ(w->grasp_locked_object(), id) << "nothing else touched it";
}

// The fingers stay where they closed for as long as the lock lasts. Held by a velocity target of
// 0 alone, one finger creeps away (faster and faster: 19 mm in 18 s of a session's carry, 25 mm
// here), the pads' contacts that take over at the lock's end find the object loose, and a
// gesture made then is disturbed.
TEST_P(GraspLock, TheFingersStayWhereTheyClosedThroughALongCarry) {
  auto w = make_world(lock_scenario(true));
  const int id = spawn_resting(*w, GetParam(), 0.50, 0.05);
  ASSERT_TRUE(pick(*w, id)) << "not held after the pick";
  ASSERT_EQ(w->grasp_locked_object(), id);
  const double opening0 = w->finger_opening();
  // Carried as an operator guides: guiding mode, a hand pushing the TCP to and fro for 20 s.
  w->arm_guiding();
  const double z0 = w->X_world_tcp().translation().z();
  const double t0 = w->time();
  double worst = 0;
  while (w->time() - t0 < 20.0) {
    // ... and holding it up (the arm's gravity compensation does not know the object).
    const Eigen::Vector3d p = w->X_world_tcp().translation();
    w->apply_flange_force(Eigen::Vector3d(4.0 * std::sin(0.5 * w->time()), 3.0 * std::cos(0.7 * w->time()), 40.0 * (z0 - p.z())), p);
    w->step();
    if (w->grasp_locked_object() != id) break;
    worst = std::max(worst, std::abs(w->finger_opening() - opening0));
  }
  EXPECT_GE(w->time() - t0, 20.0) << "the lock ended at TCP " << w->X_world_tcp().translation().transpose();
  RecordProperty("finger_opening_change_mm", std::to_string(worst * 1e3));
  EXPECT_LT(worst, 1e-4);
  EXPECT_EQ(w->held_object(), id);
}

// The arm carries the locked object's weight and no more: guided (gravity compensation for the
// arm alone, joint friction holding the rest), it rests where it was left, as with the pads'
// contacts (the oracle, run the same way). With Bullet's warm start of the lock's rows the arm
// carries 6.7 times the weight (one side only) and sags 17-58 mm in 5 s here.
TEST_P(GraspLock, AGuidedArmCarryingALockedObjectRestsWhereLeft) {
  for (const bool lock : {true, false}) {
    SCOPED_TRACE(lock ? "grasp lock" : "pads' contacts");
    auto w = make_world(lock_scenario(lock));
    const int id = spawn_resting(*w, GetParam(), 0.50, 0.05);
    ASSERT_TRUE(pick(*w, id, 0.30));
    const Eigen::Vector3d stops[] = {{0.50, 0.05, 0.30}, {0.35, 0.40, 0.25}, {0.30, -0.30, 0.24}};
    for (const auto& p : stops) {
      ASSERT_EQ(go(*w, down(p)).status, MoveStatus::Reached);
      ASSERT_EQ(w->grasp_locked_object(), lock ? id : -1);
      const double drift = guided_rest_drift(*w, 5.0);
      RecordProperty(lock ? "locked_payload_drift_mm" : "contacts_payload_drift_mm", std::to_string(drift * 1e3));
      EXPECT_LT(drift, 2e-3) << "the arm sagged under the held object at " << p.transpose();
      EXPECT_EQ(w->grasp_locked_object(), lock ? id : -1);
      EXPECT_EQ(w->held_object(), id);
      w->arm_hold();
    }
  }
}

// A steady force on the locked object (here 3 N along the closing axis, within what the pads
// carry) does not move it in the hand. Bullet's rows for a rigid body do not see the step's forces,
// so without giving them as velocity first the lock is a spring of m erp / h^2 (0.19 mm under
// this push at 1 ms steps, 0.75 mm with the free-step groups).
TEST_P(GraspLock, ASteadyPushDoesNotMoveTheLockedObjectInTheHand) {
  auto w = make_world(lock_scenario(true));
  const int id = spawn_resting(*w, GetParam(), 0.50, 0.05);
  ASSERT_TRUE(pick(*w, id, 0.24));
  ASSERT_EQ(w->grasp_locked_object(), id);
  w->step_for(0.5);
  const Eigen::Vector3d held0 = tcp_object(*w, id).translation();
  const Eigen::Vector3d y_closing = w->X_world_tcp().linear().col(1);
  double worst = 0;
  for (int i = 0; i < 3000; ++i) {
    w->apply_object_force(id, 3.0 * y_closing);
    w->step();
    worst = std::max(worst, (tcp_object(*w, id).translation() - held0).norm());
  }
  ASSERT_EQ(w->grasp_locked_object(), id) << "3 N is within what the pads carry";
  RecordProperty("locked_push_shift_mm", std::to_string(worst * 1e3));
  EXPECT_LT(worst, 1e-5);
}

// The oracle: the same pick, carry and set-down with the pads' contacts throughout. The object
// comes to rest at the same place (1 mm, 0.01 rad) and upright.
TEST_P(GraspLock, SetsDownWhereThePadsContactsSetItDown) {
  Eigen::Isometry3d rest[2];
  for (int lock = 0; lock < 2; ++lock) {
    auto w = make_world(lock_scenario(lock == 1));
    const int id = spawn_resting(*w, GetParam(), 0.50, 0.05);
    ASSERT_TRUE(pick(*w, id)) << "lock " << lock;
    ASSERT_TRUE(put_down(*w, 0.40, -0.25)) << "lock " << lock;
    w->step_for(0.5);
    rest[lock] = w->object(id)->X_world_object;
    EXPECT_GT(rest[lock].linear()(2, 2), 0.999) << "upright, lock " << lock;
    EXPECT_EQ(w->grasp_locked_object(), -1);
  }
  const double d = (rest[1].translation() - rest[0].translation()).norm();
  RecordProperty("rest_difference_mm", std::to_string(d * 1e3));
  EXPECT_LT(d, 1e-3);
  const double angle = Eigen::AngleAxisd(rest[1].linear().transpose() * rest[0].linear()).angle();
  EXPECT_LT(angle, 0.01);
}

// Lowered onto the table while held: the table's touch ends the lock at once (the pads' contacts
// decide from then on), and the grasp itself goes on.
TEST_P(GraspLock, AnythingElseTouchingTheObjectEndsTheLock) {
  auto w = make_world(lock_scenario(true));
  const auto* cls = w->cell().find_class(GetParam());
  const int id = spawn_resting(*w, GetParam(), 0.50, 0.05);
  ASSERT_TRUE(pick(*w, id));
  ASSERT_EQ(w->grasp_locked_object(), id);
  Eigen::Isometry3d X = w->X_world_tcp();
  X.translation().z() = grasp_height(*cls) + 0.005;
  ASSERT_EQ(go(*w, X, 0.2).status, MoveStatus::Reached);
  EXPECT_EQ(w->grasp_locked_object(), id) << "5 mm above the table nothing touches it yet";
  // 7 mm further down: the object meets the table (the lock ends already when Bullet's manifold
  // gets its first point, within the collision margins, before the bodies touch).
  X.translation().z() -= 0.007;
  go(*w, X, 0.05);
  EXPECT_EQ(w->grasp_locked_object(), -1) << "the table touches the object";
  EXPECT_EQ(w->held_object(), id) << "the pads still hold it";
}

// A grasp lifted off the table by a slow straight move (as a program's relative move carries it)
// is locked within a second of the lift's start. (In sessions the fingers closed on an object
// chatter, about +-0.01 m/s in a 3-step cycle that goes nowhere, so the lock judges them stopped
// by where they are: judged by their speed, it would wait up to 6 s of carrying. This scripted
// grasp does not chatter, so it passes with either test.)
TEST_P(GraspLock, ASlowlyLiftedGraspIsLockedWithinASecond) {
  auto w = make_world(lock_scenario(true));
  const int id = spawn_resting(*w, GetParam(), 0.50, 0.05);
  const auto* cls = w->cell().find_class(GetParam());
  actuate_gripper(*w, false, 1.5);
  ASSERT_EQ(go(*w, down({0.50, 0.05, 0.20})).status, MoveStatus::Reached);
  ASSERT_EQ(go(*w, down({0.50, 0.05, grasp_height(*cls)}), 0.2).status, MoveStatus::Reached);
  ASSERT_TRUE(actuate_gripper(*w, true, 2.0));
  EXPECT_EQ(w->held_object(), id);
  // A slow straight lift of 17 cm (about 3 s), as a program's relative move carries it.
  const double t_lift = w->time();
  double t_locked = -1;
  MoveOptions o;
  o.max_tcp_speed = 0.1;
  o.on_step = [&](const World& ww) {
    if (t_locked < 0 && ww.grasp_locked_object() == id) t_locked = ww.time() - t_lift;
  };
  ASSERT_EQ(move_linear(*w, down({0.50, 0.05, 0.20}), o).status, MoveStatus::Reached);
  RecordProperty("locked_after_s", std::to_string(t_locked));
  EXPECT_GE(t_locked, 0.0) << "never locked in the lift";
  EXPECT_LT(t_locked, 1.0) << "locked within a second of the lift's start";
}

INSTANTIATE_TEST_SUITE_P(Classes, GraspLock, ::testing::Values("dip", "place"));

// A load the lock could carry but the pads might not (beyond grasp_lock_load of 2 mu F) ends it; a
// small one does not.
TEST(GraspLockLoad, AForceBeyondWhatThePadsCarryEndsTheLock) {
  auto w = make_world(lock_scenario(true));
  const int id = spawn_resting(*w, "place", 0.50, 0.05);
  ASSERT_TRUE(pick(*w, id));
  ASSERT_EQ(w->grasp_locked_object(), id);
  const auto& s = w->cell();
  const double capacity = 2.0 * s.find_class("place")->friction * s.robot.pad_friction * s.robot.grip_force;
  for (int i = 0; i < 200; ++i) {
    w->apply_object_force(id, {0, 0, -0.2 * capacity});
    w->step();
  }
  EXPECT_EQ(w->grasp_locked_object(), id) << "a fifth of the capacity is carried";
  for (int i = 0; i < 50 && w->grasp_locked_object() == id; ++i) {
    w->apply_object_force(id, {0, 0, -0.8 * capacity});
    w->step();
  }
  EXPECT_EQ(w->grasp_locked_object(), -1) << "0.8 of the capacity is beyond grasp_lock_load 0.5";
}

TEST(GraspLockLoad, OpeningTheGripperLetsTheObjectFall) {
  auto w = make_world(lock_scenario(true));
  const auto* cls = w->cell().find_class("dip");
  const int id = spawn_resting(*w, "dip", 0.50, 0.05);
  ASSERT_TRUE(pick(*w, id, 0.12));
  ASSERT_EQ(w->grasp_locked_object(), id);
  w->arm_hold();
  w->step_for(3.0);  // longer than Bullet's 2 s before sleeping
  w->set_gripper(ersa::ToolState::Open);
  EXPECT_EQ(w->grasp_locked_object(), -1);
  w->step_for(0.6);
  EXPECT_LT(w->object(id)->X_world_object.translation().z(), 0.5 * cls->height() + 0.005);
  EXPECT_EQ(w->held_object(), -1);
}

// A program may command "closed" again while the gripper holds: a locked grasp must stay as it is
// (the fingers driven closed would meet nothing, the pads' pairs being out of the pipeline).
TEST(GraspLockLoad, ClosingAgainKeepsTheLockedGrasp) {
  auto w = make_world(lock_scenario(true));
  const int id = spawn_resting(*w, "place", 0.50, 0.05);
  ASSERT_TRUE(pick(*w, id));
  ASSERT_EQ(w->grasp_locked_object(), id);
  const double opening = w->finger_opening();
  w->set_gripper(ersa::ToolState::Closed);
  w->step_for(1.0);
  EXPECT_EQ(w->grasp_locked_object(), id);
  EXPECT_EQ(w->held_object(), id);
  EXPECT_NEAR(w->finger_opening(), opening, 1e-4);
}

TEST(GraspLockLoad, SameInputsSameState) {
  auto run = [] {
    auto w = make_world(lock_scenario(true));
    const int id = spawn_resting(*w, "dip", 0.50, 0.05);
    EXPECT_TRUE(pick(*w, id));
    EXPECT_EQ(w->grasp_locked_object(), id);
    EXPECT_TRUE(put_down(*w, 0.40, -0.25));
    return w->state_hash();
  };
  EXPECT_EQ(run(), run());
}
