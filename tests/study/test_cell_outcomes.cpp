// The cell beyond the default case: what the task checker calls "at rest, released",
// the floor as a named outcome, the fifth cube when every cross is occupied, and the image
// cross-check using the checker's own definitions with the arm out of the picture.
#include <gtest/gtest.h>

#include "study/task_checker.hpp"
#include "study_support.hpp"
#include "world/controllers/motion.hpp"
#include "world/world.hpp"
#if ERSA_HAVE_CELL
#include "study/cell_views.hpp"
#endif

using namespace study;
using namespace study::test;

namespace {

std::unique_ptr<world::World> empty_cell() {
  task::Scenario s = study_scenario();
  s.arrivals.sequence.clear();
  auto w = world::World::create(s);
  if (!w) throw std::runtime_error(w.error().message);
  return std::move(*w);
}

Eigen::Isometry3d at(double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

Eigen::Isometry3d gripper_down(double x, double y, double z) {
  Eigen::Isometry3d X = at(x, y, z);
  X.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return X;
}

}  // namespace

TEST(RestState, OnTheTableOnTheFloorHeldAndHovering) {
  auto w = empty_cell();
  const int table_cube = w->spawn_object("place", at(0.45, 0.15, 0.0205));
  const int floor_cube = w->spawn_object("place", at(1.2, 0.0, -w->cell().table.height + 0.0205));
  w->step_for(0.5);
  RestState r = rest_state(*w, table_cube);
  EXPECT_TRUE(r.at_rest);
  EXPECT_EQ(r.below, world::BodyKind::Table);
  EXPECT_LT(std::abs(r.gap), 1e-3);
  EXPECT_TRUE(resting_upright_on_table(*w, table_cube));
  r = rest_state(*w, floor_cube);
  EXPECT_TRUE(r.at_rest) << "gap " << r.gap;
  EXPECT_EQ(r.below, world::BodyKind::Floor) << "the floor is under the room, at the table legs' foot";
  EXPECT_FALSE(resting_upright_on_table(*w, floor_cube));

  // Held in the closed gripper and lifted: touching the robot, far above the table.
  world::actuate_gripper(*w, false, 1.5);
  ASSERT_EQ(world::move_to(*w, gripper_down(0.45, 0.15, 0.20)).status, world::MoveStatus::Reached);
  ASSERT_EQ(world::move_to(*w, gripper_down(0.45, 0.15, 0.025)).status, world::MoveStatus::Reached);
  ASSERT_TRUE(world::actuate_gripper(*w, true, 2.0));
  ASSERT_EQ(world::move_to(*w, gripper_down(0.45, 0.15, 0.20)).status, world::MoveStatus::Reached);
  r = rest_state(*w, table_cube);
  EXPECT_TRUE(r.slow) << "held still: slow like a resting object";
  EXPECT_TRUE(r.touching_robot);
  EXPECT_FALSE(r.at_rest) << "a held object is never at rest, released";
  EXPECT_GT(r.gap, 0.1);

  // A motionless object in mid-air (as a cylinder carried up on an open finger looks to a checker
  // that tests speed alone).
  const int hovering = w->spawn_object("dip", at(0.60, -0.10, 0.30));
  r = rest_state(*w, hovering);
  EXPECT_TRUE(r.slow);
  EXPECT_FALSE(r.touching_robot);
  EXPECT_FALSE(r.at_rest) << "gap " << r.gap;
  EXPECT_NEAR(r.gap, 0.27, 2e-3);
}

namespace {
// The reference program's set-down moved 40 cm to the left (world -y) of the free cross: past the
// table's edge (y = -0.65), above nothing.
ersa::Program reference_putting_down_past_the_edge() {
  auto p = reference_json();
  auto& pos = transition(p, "cross_check", "cross_at")["update"]["pose"]["position"];
  pos[1] = 0.40;  // tool y is world -y with the gripper pointing down
  return program_from(p);
}
}  // namespace

TEST(CellOutcome, PutDownPastTheTableEdgeIsReachedAndEndsOnTheFloor) {
  task::Scenario s = study_scenario();
  s.arrivals.sequence = {"place"};
  const auto out = run(s, reference_putting_down_past_the_edge());
  SCOPED_TRACE(describe(out));
  ASSERT_EQ(out.report.objects.size(), 1u);
  const auto& o = out.report.objects[0];
  EXPECT_EQ(o.outcome, Outcome::OnFloor) << o.detail;
  EXPECT_EQ(o.rests_on, "floor");
  EXPECT_TRUE(o.counted);
  ASSERT_TRUE(o.X_final);
  EXPECT_NEAR(o.X_final->translation().z(), -s.table.height + 0.02, 0.005) << "on the floor, not falling for ever";
  // Let go at y = -0.70, 5 cm past the edge: it lands below there and may tumble a few cm (seen:
  // 6.5 cm back under the table top after a 0.72 m fall).
  EXPECT_NEAR(o.X_final->translation().y(), -0.70, 0.10) << "below where it was let go, past the table edge";
  EXPECT_EQ(out.report.objects_total, 1);
  EXPECT_EQ(out.report.objects_correct, 0);
}

// docs/scoring.md, "When every cross is occupied": a place object released while no cross was
// free is `no_free_cross` and not counted; the reference program walks on past the last cross.
TEST(CellOutcome, FifthCubeWithEveryCrossOccupiedIsNotCounted) {
  task::Scenario s = study_scenario();
  s.arrivals.sequence = {"place", "dip"};
  s.fixture("crosses").occupied = {0, 1, 2, 3};
  auto p = reference_json();
  const auto out = run(s, program_from(p));
  SCOPED_TRACE(describe(out));
  ASSERT_EQ(out.report.objects.size(), 2u);
  const auto& cube = out.report.objects[0];
  EXPECT_EQ(cube.outcome, Outcome::NoFreeCross) << cube.detail;
  EXPECT_FALSE(cube.counted);
  EXPECT_EQ(out.report.objects_not_counted, 1);
  EXPECT_EQ(out.report.objects_total, 1) << "only the dip object counts";
  // The reference program's behaviour then (documented in docs/scoring.md): past the last cross
  // (y = -0.70) it sees nothing, puts the cube down beyond the table's edge, and goes on.
  EXPECT_EQ(cube.rests_on, "floor");
  EXPECT_EQ(out.report.objects[1].outcome, Outcome::Correct) << "the run goes on with the next arrival";
  EXPECT_EQ(out.run.end, ersa::RunEnd::Idle);
  std::printf("reference program, fifth cube: run end %s, last move %s, cube rests on %s at (%.3f, %.3f, %.3f); dip object %s\n",
              std::string(ersa::to_string(out.run.end)).c_str(), std::string(ersa::to_string(out.last_move)).c_str(),
              cube.rests_on.c_str(), cube.X_final ? cube.X_final->translation().x() : 0.0,
              cube.X_final ? cube.X_final->translation().y() : 0.0, cube.X_final ? cube.X_final->translation().z() : 0.0,
              std::string(to_string(out.report.objects[1].outcome)).c_str());
}

#if ERSA_HAVE_CELL
TEST(ImageCheck, FallenOrTiltedCubesAreNotRestingUprightOnTheTable) {
  auto w = empty_cell();
  w->spawn_object("place", at(0.45, 0.15, 0.0205));  // upright on the table: must be matched
  w->step_for(0.3);
  // A cube tilted 15 deg with its lowest edge on the table, motionless (judged at this instant,
  // before it tips): beyond the checker's 10 deg (a 20 deg bound would pass it).
  const double th = 15.0 * M_PI / 180.0;
  Eigen::Isometry3d X_tilted = at(0.60, -0.15, 0.02 * (std::cos(th) + std::sin(th)) + 2e-4);
  X_tilted.linear() = Eigen::AngleAxisd(th, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const int tilted = w->spawn_object("place", X_tilted);
  // On the floor, which a check without a lower height bound counts as on the table.
  const int floored = w->spawn_object("place", at(0.85, 0.0, -w->cell().table.height + 0.0205));
  const RestState rt = rest_state(*w, tilted);
  EXPECT_TRUE(rt.at_rest) << "gap " << rt.gap;
  EXPECT_NEAR(rt.tilt, th, 1e-6);
  const auto j = top_camera_check(*w);
  ASSERT_TRUE(j["available"].get<bool>()) << j.dump();
  EXPECT_EQ(j["ground_truth"].get<int>(), 1) << "only the upright cube on the table: " << j.dump();
  ASSERT_EQ(j["matched"].size(), 1u) << j.dump();
  EXPECT_NE(j["matched"][0]["id"].get<int>(), tilted);
  EXPECT_NE(j["matched"][0]["id"].get<int>(), floored);
  for (const auto& m : j["missing"]) ADD_FAILURE() << "missing " << m.dump();
}

TEST(ImageCheck, TheArmDoesNotHideACubeFromTheFinalFrame) {
  auto w = empty_cell();
  w->spawn_object("place", at(0.45, 0.10, 0.0205));
  w->step_for(0.3);
  // The gripper right above the cube, as a program ends after letting go.
  ASSERT_EQ(world::move_to(*w, gripper_down(0.45, 0.10, 0.12)).status, world::MoveStatus::Reached);
  ImageCheckConfig with_arm;
  with_arm.hide_robot = false;
  const auto seen_with_arm = top_camera_check(*w, "", with_arm);
  const auto j = top_camera_check(*w);
  EXPECT_EQ(j["ground_truth"].get<int>(), 1) << j.dump();
  EXPECT_TRUE(j["agree"].get<bool>()) << j.dump();
  EXPECT_FALSE(j["robot_drawn"].get<bool>());
  // The same frame with the arm drawn shows why: the gripper covers the cube.
  EXPECT_FALSE(seen_with_arm["agree"].get<bool>()) << "the arm no longer hides the cube; pick a pose where it does: "
                                                    << seen_with_arm.dump();
}
#endif
