// The cell in Bullet: the builder against KDL, holding, reaching, guiding, grasping through a
// dip, determinism.
#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "cell_helpers.hpp"
#include "robot/dynamics.hpp"
#include "robot/kinematics.hpp"
#include "ersa/session_log.hpp"
#include "task/task_run.hpp"  // SameSeedSameHash: the cell with its arrivals

using namespace world;
using namespace world::test;

namespace {
std::unique_ptr<World> make_world(const Scenario& s) {
  auto w = World::create(s);
  if (!w) throw std::runtime_error(w.error().message);
  return std::move(*w);
}
Scenario no_arrivals() {
  Scenario s = study_scenario();
  s.arrivals.sequence.clear();
  return s;
}
}  // namespace

TEST(World, BulletBuilderMatchesKdl) {
  auto w = make_world(no_arrivals());
  ersa::robot::RobotData data(w->robot_model());
  std::mt19937_64 rng(3);
  for (int k = 0; k < 10; ++k) {
    Vector7d q;
    for (int i = 0; i < 7; ++i) q[i] = (double(rng() >> 11) * 0x1.0p-53 - 0.5) * 2.0;
    w->reset_arm(q);
    const Eigen::Isometry3d a = w->X_world_link_bullet("tcp");
    const Eigen::Isometry3d b = w->X_world_tcp();
    EXPECT_LT((a.translation() - b.translation()).norm(), 1e-9);
    EXPECT_LT((a.linear() - b.linear()).norm(), 1e-9);
    // The controllers' inverse dynamics (one Newton-Euler pass) equal M(q) qdd + g(q) of the
    // robot library (its mass matrix and gravity torques).
    Vector7d qdd, tau, tau0;
    for (int i = 0; i < 7; ++i) qdd[i] = (double(rng() >> 11) * 0x1.0p-53 - 0.5) * 10.0;
    w->dynamics().inverse_dynamics(q, qdd, tau);
    w->dynamics().inverse_dynamics(q, Vector7d::Zero(), tau0);
    const Vector7d g = ersa::robot::gravity_torques(w->robot_model(), data, q);
    EXPECT_LT((tau0 - g).norm(), 1e-9);
    EXPECT_LT((tau - (ersa::robot::mass_matrix(w->robot_model(), data, q) * qdd + g)).norm(), 1e-9);
    EXPECT_GT((tau - g).norm(), 1e-3);  // qdd matters
  }
}

TEST(World, HoldsPoseTenSeconds) {
  auto w = make_world(no_arrivals());
  const Eigen::Vector3d p0 = w->X_world_tcp().translation();
  double worst = 0;
  for (int i = 0; i < 10000; ++i) {
    w->step();
    worst = std::max(worst, (w->X_world_tcp().translation() - p0).norm());
  }
  RecordProperty("hold_drift_mm", std::to_string(worst * 1e3));
  EXPECT_LT(worst, 0.5e-3);
}

TEST(World, ReachesRandomTargetsAndReportsUnreachable) {
  auto w = make_world(no_arrivals());
  std::mt19937_64 rng(11);
  auto u = [&](double lo, double hi) { return lo + (hi - lo) * double(rng() >> 11) * 0x1.0p-53; };
  double worst_p = 0, worst_r = 0;
  // Reachable by construction: forward kinematics of random configurations near the start
  // one, kept when the TCP lies in the cell's working region.
  ersa::robot::RobotData data(w->robot_model());
  ASSERT_EQ(go(*w, down({0.45, 0.0, 0.30})).status, MoveStatus::Reached);
  const Vector7d q_start = w->q();
  int k = 0;
  for (int tries = 0; k < 20; ++tries) {
    ASSERT_LT(tries, 100000);
    Vector7d q;
    for (int i = 0; i < 7; ++i)
      q[i] = std::clamp(q_start[i] + u(-0.6, 0.6), w->robot_model().q_lower()[i] + 0.05, w->robot_model().q_upper()[i] - 0.05);
    const Eigen::Isometry3d X = w->X_world_base() * ersa::robot::X_base_tcp(w->robot_model(), data, q);
    const Eigen::Vector3d p = X.translation();
    if (p.z() < 0.12 || p.z() > 0.5 || p.x() < 0.25 || p.x() > 0.7 || std::abs(p.y()) > 0.4) continue;
    if (X.linear()(2, 2) > -0.5) continue;  // gripper roughly down, as in the cell
    ++k;
    const auto r = go(*w, X);
    EXPECT_EQ(r.status, MoveStatus::Reached) << k << ": " << r.message;
    const auto e = ersa::robot::pose_error(w->X_world_tcp(), X);
    worst_p = std::max(worst_p, e.position);
    worst_r = std::max(worst_r, e.orientation);
    EXPECT_LT(e.position, 1e-3);
    EXPECT_LT(e.orientation, 0.5 * M_PI / 180);
  }
  RecordProperty("reach_worst_mm", std::to_string(worst_p * 1e3));
  RecordProperty("reach_worst_deg", std::to_string(worst_r * 180 / M_PI));
  const Vector7d q_before = w->q();
  const auto r = go(*w, down({1.6, 0.0, 0.3}));
  EXPECT_EQ(r.status, MoveStatus::Unreachable);
  EXPECT_LT((w->q() - q_before).norm(), 1e-6);  // did not move
}

TEST(World, GuidingPushMovesThenRests) {
  auto w = make_world(no_arrivals());
  ASSERT_EQ(go(*w, down({0.45, 0.0, 0.30})).status, MoveStatus::Reached);
  w->arm_guiding();
  const Eigen::Vector3d p0 = w->X_world_tcp().translation();
  // 10 N along +x at the flange for 0.3 s.
  for (int i = 0; i < 300; ++i) {
    w->apply_flange_force({10, 0, 0}, w->X_world_flange().translation());
    w->step();
  }
  const double moved = (w->X_world_tcp().translation() - p0).norm();
  EXPECT_GT(moved, 0.01) << "a 10 N push must move the arm";
  // Comes to rest within 0.5 s: TCP speed below 1 mm/s.
  Eigen::Vector3d last = w->X_world_tcp().translation();
  double rest_at = -1;
  for (int i = 0; i < 1000; ++i) {
    w->step();
    const Eigen::Vector3d p = w->X_world_tcp().translation();
    const double v = (p - last).norm() / w->dt();
    last = p;
    if (v < 1e-3 && rest_at < 0) rest_at = 0.001 * (i + 1);
    if (v >= 1e-3) rest_at = -1;
  }
  RecordProperty("guiding_moved_mm", std::to_string(moved * 1e3));
  RecordProperty("guiding_rest_s", std::to_string(rest_at));
  EXPECT_GE(rest_at, 0.0);
  EXPECT_LE(rest_at, 0.5);
  const Eigen::Vector3d p_rest = w->X_world_tcp().translation();
  w->step_for(5.0);
  const double drift = (w->X_world_tcp().translation() - p_rest).norm();
  RecordProperty("guiding_drift_mm", std::to_string(drift * 1e3));
  EXPECT_LT(drift, 2e-3);
}

// The gravity model the guiding mode compensates with does not know what the gripper holds: a
// held object is an unmodelled payload (the cylinder, 80 g, about 0.5 N m on the shoulder). Joint
// friction must keep the released arm where the hand left it; a push must still move it.
TEST(World, GuidingWithAnUnmodelledPayloadRestsWhereLeft) {
  auto w = make_world(no_arrivals());
  Eigen::Isometry3d X0 = Eigen::Isometry3d::Identity();
  X0.translation() = Eigen::Vector3d(0.50, 0.05, 0.0305);
  const int id = w->spawn_object("dip", X0);
  w->step_for(0.3);
  ASSERT_TRUE(pick(*w, id, 0.30));
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.50, 0.05, 0.30), Eigen::Vector3d(0.35, 0.40, 0.25), Eigen::Vector3d(0.30, -0.30, 0.24)}) {
    ASSERT_EQ(go(*w, down(p)).status, MoveStatus::Reached);
    const double drift = guided_rest_drift(*w, 5.0);
    RecordProperty("payload_drift_mm", std::to_string(drift * 1e3));
    EXPECT_LT(drift, 2e-3) << "the arm sagged under the held object at " << p.transpose();
    EXPECT_EQ(w->held_object(), id);
    // A 10 N push for 0.3 s still moves it.
    const Eigen::Vector3d before = w->X_world_tcp().translation();
    for (int i = 0; i < 300; ++i) {
      w->apply_flange_force({0, 10, 0}, w->X_world_flange().translation());
      w->step();
    }
    w->step_for(0.5);
    EXPECT_GT((w->X_world_tcp().translation() - before).norm(), 0.005) << "a push must move the loaded arm";
    w->arm_hold();
  }
}

class Grasp : public ::testing::TestWithParam<std::string> {};

TEST_P(Grasp, HoldsThroughDipAndRestsWhereReleased) {
  auto w = make_world(no_arrivals());
  Eigen::Isometry3d X0 = Eigen::Isometry3d::Identity();
  const auto* cls = w->cell().find_class(GetParam());
  X0.translation() = Eigen::Vector3d(0.50, 0.05, 0.5 * cls->height() + 0.0005);
  const int id = w->spawn_object(GetParam(), X0);
  w->step_for(0.3);
  ASSERT_TRUE(pick(*w, id)) << "not held after the pick";
  // The gear constraint keeps the fingers symmetric (the object's 20 mm half-width each).
  EXPECT_NEAR(w->finger_position(0), w->finger_position(1), 1e-3);
  auto rel = [&] { return Eigen::Isometry3d(w->X_world_tcp().inverse() * w->object(id)->X_world_object); };
  const Eigen::Isometry3d held0 = rel();
  const auto& c = w->cell().fixture("container");
  const double dip_depth = 0.03;  // the study's dip role
  // Start so that 10 cm down brings the object's bottom 1 cm below the dip depth.
  const double bottom_offset = w->X_world_tcp().translation().z() - (w->object(id)->X_world_object.translation().z() - 0.5 * cls->height());
  const double top = c.rim_height - dip_depth - 0.01 + bottom_offset + 0.10;
  ASSERT_EQ(go(*w, down({c.center[0], c.center[1], top})).status, MoveStatus::Reached);
  double worst_slip = 0;
  for (int dip = 0; dip < 2; ++dip) {
    // Down 10 cm into the container and up again, 0.5 m/s peak.
    EXPECT_EQ(go(*w, down({c.center[0], c.center[1], top - 0.10}), 0.5).status, MoveStatus::Reached);
    const double bottom = w->object(id)->X_world_object.translation().z() - 0.5 * cls->height();
    EXPECT_LT(bottom, c.rim_height - dip_depth) << "the object must enter dip_depth below the rim";
    EXPECT_EQ(w->held_object(), id);
    EXPECT_EQ(go(*w, down({c.center[0], c.center[1], top}), 0.5).status, MoveStatus::Reached);
    EXPECT_EQ(w->held_object(), id) << "dropped during dip " << dip;
    worst_slip = std::max(worst_slip, (rel().translation() - held0.translation()).norm());
  }
  RecordProperty("slip_mm", std::to_string(worst_slip * 1e3));
  EXPECT_LT(worst_slip, 3e-3);
  // Set it down on the table and let go.
  const int held = w->held_object();
  ASSERT_EQ(held, id);
  Eigen::Isometry3d X = w->X_world_tcp();
  X.translation() = Eigen::Vector3d(0.45, -0.10, 0.20);
  ASSERT_EQ(go(*w, X).status, MoveStatus::Reached);
  X.translation().z() = grasp_height(*cls) + 0.001;
  ASSERT_EQ(go(*w, X, 0.2).status, MoveStatus::Reached);
  w->set_gripper(ersa::ToolState::Open);
  w->step_for(0.02);
  const Eigen::Vector3d p_release = w->object(id)->X_world_object.translation();
  actuate_gripper(*w, false, 1.5);
  X.translation().z() = 0.20;
  ASSERT_EQ(go(*w, X, 0.3).status, MoveStatus::Reached);
  w->step_for(0.5);
  const auto o = w->object(id);
  const double d = (Eigen::Vector2d(o->X_world_object.translation().head<2>()) - p_release.head<2>()).norm();
  RecordProperty("rest_from_release_mm", std::to_string(d * 1e3));
  EXPECT_LT(d, 2e-3);
  EXPECT_GT(o->X_world_object.linear()(2, 2), 0.999) << "upright";
}

// Hand-taught poses are a fraction of a degree off vertical and the grasp is rarely centred. The
// finger pair must hold the object where it closed on it (its common mode must not creep while
// both fingers sit at their force cap, even under a sideways push along the closing axis), and an
// object set down off vertical and released must come to rest promptly, so the attendant can take
// it away before the program looks again. (The creep check fails without the gear constraint's
// position feedback: 0.02-0.03 mm here, 19 mm in 9 s in a taught program's run. The wobble seen in
// that run, cured by the objects' rolling friction, is not reproduced by this simpler release.)
TEST_P(Grasp, TiltedGripperHoldsAndReleasedObjectRests) {
  auto w = make_world(no_arrivals());
  const auto* cls = w->cell().find_class(GetParam());
  Eigen::Isometry3d X0 = Eigen::Isometry3d::Identity();
  X0.translation() = Eigen::Vector3d(0.50, 0.051, 0.5 * cls->height() + 0.0005);
  const int id = w->spawn_object(GetParam(), X0);
  w->step_for(0.3);
  const Eigen::Matrix3d R_tilt =
      (Eigen::AngleAxisd(0.008, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(-0.006, Eigen::Vector3d::UnitY())).toRotationMatrix();
  auto tilted = [&](const Eigen::Vector3d& p) {
    Eigen::Isometry3d X = down(p, M_PI);
    X.linear() = R_tilt * X.linear();
    return X;
  };
  actuate_gripper(*w, false, 1.5);
  ASSERT_EQ(go(*w, tilted({0.50, 0.05, 0.20})).status, MoveStatus::Reached);
  ASSERT_EQ(go(*w, tilted({0.50, 0.05, grasp_height(*cls)}), 0.2).status, MoveStatus::Reached);
  ASSERT_TRUE(actuate_gripper(*w, true, 2.0));
  auto rel = [&] { return Eigen::Vector3d((w->X_world_tcp().inverse() * w->object(id)->X_world_object).translation()); };
  ASSERT_EQ(go(*w, tilted({0.50, 0.05, 0.24}), 0.3).status, MoveStatus::Reached);
  const Eigen::Vector3d held0 = rel();
  // 5 s of a 3 N push along the closing axis (the TCP's y), then carried about.
  const Eigen::Vector3d y_closing = w->X_world_tcp().linear().col(1);
  for (int i = 0; i < 5000; ++i) {
    w->apply_object_force(id, 3.0 * y_closing);
    w->step();
  }
  ASSERT_EQ(w->held_object(), id);
  double worst = (rel() - held0).norm();
  const Eigen::Vector3d stops[] = {{0.30, -0.30, 0.24}, {0.30, -0.40, 0.24}, {0.30, -0.50, 0.24}, {0.30, -0.60, 0.24}};
  for (const auto& p : stops) {
    ASSERT_EQ(go(*w, tilted(p)).status, MoveStatus::Reached);
    w->step_for(0.5);
    ASSERT_EQ(w->held_object(), id);
    worst = std::max(worst, (rel() - held0).norm());
  }
  RecordProperty("tilted_slip_mm", std::to_string(worst * 1e3));
  EXPECT_LT(worst, 1e-5) << "the object slid between the pads";
  EXPECT_NEAR(w->finger_position(0), w->finger_position(1), 1e-3) << "the finger pair's common mode crept";
  // Down to 2 mm above its resting height, open, retreat: it must rest within 1.5 s of the release.
  ASSERT_EQ(go(*w, tilted({0.30, -0.60, grasp_height(*cls) + 0.002}), 0.2).status, MoveStatus::Reached);
  w->set_gripper(ersa::ToolState::Open);
  const double t_release = w->time();
  double rest_at = -1;
  bool retreated = false;
  while (w->time() < t_release + 3.0) {
    w->step();
    if (!retreated && w->time() > t_release + 0.6) {  // the fingers are clear: retreat while it settles
      retreated = true;
      ASSERT_EQ(go(*w, tilted({0.30, -0.60, 0.20}), 0.3).status, MoveStatus::Reached);
    }
    const auto ob = w->object(id);
    const bool still = ob->v_world.norm() < 0.005 && ob->w_world.norm() < 0.05;
    if (still && rest_at < 0) rest_at = w->time() - t_release;
    if (!still) rest_at = -1;
  }
  RecordProperty("rest_after_release_s", std::to_string(rest_at));
  EXPECT_GE(rest_at, 0.0) << "still moving 3 s after the release";
  EXPECT_LT(rest_at, 1.5);
  EXPECT_GT(w->object(id)->X_world_object.linear()(2, 2), 0.999) << "upright";
}

INSTANTIATE_TEST_SUITE_P(Classes, Grasp, ::testing::Values("dip", "place"));

// The after-step rules (a task's arrivals and attendant, sim/task) run once at the end of every
// step, real, skipped as quiet or inside a free-step group, in the order added, before the step
// observer; a removed rule no longer runs.
TEST(World, AfterStepRulesRunEveryStepBeforeTheObserver) {
  auto w = make_world(no_arrivals());
  ASSERT_TRUE(w->cell().physics.skip_quiet);
  ASSERT_GT(w->cell().physics.free_step_factor, 1);
  std::int64_t first = 0, second = 0, observed = 0;
  bool order_ok = true;
  const int a = w->add_after_step([&](World& ww) {
    ++first;
    order_ok = order_ok && first == ww.step_count() && second == first - 1 && observed == first - 1;
  });
  w->add_after_step([&](World&) { ++second; });
  w->set_step_observer([&](const World&) {
    ++observed;
    order_ok = order_ok && second == observed;
  });
  w->step_for(4.0);  // the arm holds: free-step groups, then quiet steps once everything rests
  EXPECT_GT(w->grouped_step_count(), 0);
  EXPECT_GT(w->skipped_step_count(), 0);
  EXPECT_EQ(first, w->step_count());
  EXPECT_EQ(second, w->step_count());
  EXPECT_TRUE(order_ok);
  w->remove_after_step(a);
  w->step_for(0.1);
  EXPECT_EQ(first, 4000);
  EXPECT_EQ(second, w->step_count());
}

TEST(World, SameSeedSameHash) {
  auto run = [] {
    Scenario s = study_scenario();
    s.fixture("crosses").occupied = {1};
    auto w = make_world(s);
    task::TaskRun task(*w, s);
    w->step_for(1.0);  // the first object arrives at 0.5 s
    const auto objs = w->objects();
    int arrived = -1;
    for (const auto& o : objs)
      if (o.class_name == "dip") arrived = o.id;
    EXPECT_GE(arrived, 0);
    pick(*w, arrived, 0.15);  // motion and contacts
    while (w->time() < 10.0 - 1e-9) w->step();
    return w->state_hash();
  };
  const auto a = run(), b = run();
  EXPECT_EQ(a, b);
  // And it changes with the state: a different seed moves the arrival.
  Scenario s2 = study_scenario();
  s2.random_seed = 99;
  auto w2 = make_world(s2);
  task::TaskRun task2(*w2, s2);
  w2->step_for(1.0);
  const Scenario s1 = study_scenario();
  auto w1 = make_world(s1);
  task::TaskRun task1(*w1, s1);
  w1->step_for(1.0);
  EXPECT_NE(w1->state_hash(), w2->state_hash());
}

// A participant who stops to think holds the arm still with the gripper closed, longer than
// Bullet's 2 s before an object at rest sleeps (physics.object_sleeping, the default): opening the
// fingers must still let the object go. (A let-go cube that stays up lies on another object,
// docs/operator.md.)
TEST(World, AnObjectHeldStillFallsWhenTheGripperOpens) {
  auto w = make_world(no_arrivals());
  ASSERT_TRUE(w->cell().physics.object_sleeping) << "the shipped stepping lets objects sleep";
  const auto* cls = w->cell().find_class("place");
  ASSERT_NE(cls, nullptr);
  Eigen::Isometry3d X0 = Eigen::Isometry3d::Identity();
  X0.translation() = Eigen::Vector3d(0.50, 0.05, 0.5 * cls->height() + 0.0005);
  const int id = w->spawn_object("place", X0);
  w->step_for(0.3);
  ASSERT_TRUE(pick(*w, id, 0.12)) << "not held after the pick";
  w->arm_hold();
  w->step_for(4.0);  // still for longer than Bullet's 2 s before sleeping
  ASSERT_EQ(w->held_object(), id);
  const double z_held = w->object(id)->X_world_object.translation().z();
  w->set_gripper(ersa::ToolState::Open);
  w->step_for(0.6);  // the fingers open in about 0.5 s; a 10 cm fall takes 0.14 s
  const double z = w->object(id)->X_world_object.translation().z();
  EXPECT_LT(z, 0.5 * cls->height() + 0.005) << "the object stayed at " << z << " m (held at " << z_held << " m)";
}

// Closed on nothing, the fingers sit up to about 0.1 mm past their closed limit (Bullet's limit rows are
// soft), so finger_opening() goes slightly negative. The session log records the gripper's
// reading, clamped at 0 as the real gripper's encoder reports it: its own reader refuses a
// negative opening ("field \"gripper\" (opening in m) is negative"), which a novice of
// session_bench and 1 of 100 population participants would otherwise write.
TEST(World, AGripperClosedOnNothingIsLoggedReadably) {
  auto w = make_world(no_arrivals());
  std::ostringstream log;
  ersa::session::SessionWriter writer(log, ersa::session::Header{});
  w->set_gripper(ersa::ToolState::Closed);
  double lowest = 1.0;
  for (int i = 0; i < 3000; ++i) {
    w->step();
    lowest = std::min(lowest, w->finger_opening());
    EXPECT_GE(w->gripper_reading(), 0.0);
    ersa::session::Sample s;
    s.t = w->time();
    for (int k = 0; k < 7; ++k) s.q[k] = w->q()[k];
    s.gripper = w->gripper_reading();
    writer.write(s);
  }
  RecordProperty("lowest_opening_um", std::to_string(lowest * 1e6));
  EXPECT_LT(lowest, 0.0) << "the fingers no longer pass their limit: this test has lost its situation";
  EXPECT_LT(w->gripper_reading(), 1e-3) << "closed";
  std::istringstream in(log.str());
  const auto read = ersa::session::read_session(in, "closed_on_nothing.jsonl");
  ASSERT_TRUE(read) << read.error().message;
  EXPECT_EQ(read->samples.size(), 3000u);
}
