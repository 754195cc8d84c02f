// The World's RobotPort: vertical moves are straight lines, transfers approach vertically,
// unreachable targets do not move the arm, the gripper closes on an object, time passes in wait().
#include <gtest/gtest.h>

#include "study/ground_truth_perception.hpp"
#include "study_support.hpp"
#include "task/task_run.hpp"
#include "world/cell_robot_port.hpp"
#include "world/world.hpp"

using namespace study::test;

namespace {
std::unique_ptr<world::World> make_world(const task::Scenario& s) {
  auto w = world::World::create(s);
  if (!w) throw std::runtime_error(w.error().message);
  return std::move(*w);
}
ersa::Pose down(double x, double y, double z, ersa::ToolState tool = ersa::ToolState::Open) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  X.translation() << x, y, z;
  return {X, tool};
}
}  // namespace

TEST(CellRobotPort, VerticalMoveIsAStraightLineAndTransferEndsVertically) {
  task::Scenario s = study_scenario();
  s.arrivals.sequence.clear();
  auto w = make_world(s);
  world::CellRobotPort port(*w);
  ASSERT_EQ(port.move_to(down(0.45, 0.10, 0.30)), ersa::MoveOutcome::Reached);
  // Straight down 15 cm: the TCP never leaves the vertical line by more than 1 mm (oracle: the line).
  double worst = 0;
  port.set_step_observer([&](const world::World& ww) {
    const Eigen::Vector3d p = ww.X_world_tcp().translation();
    worst = std::max(worst, std::hypot(p.x() - 0.45, p.y() - 0.10));
  });
  ASSERT_EQ(port.move_to(down(0.45, 0.10, 0.15)), ersa::MoveOutcome::Reached);
  EXPECT_LT(worst, 1e-3);
  EXPECT_LT((w->X_world_tcp().translation() - Eigen::Vector3d(0.45, 0.10, 0.15)).norm(), 1e-3);
  // A transfer to a lower target: the last approach_distance is vertical above the target.
  std::vector<Eigen::Vector3d> path;
  port.set_step_observer([&](const world::World& ww) { path.push_back(ww.X_world_tcp().translation()); });
  ASSERT_EQ(port.move_to(down(0.30, -0.30, 0.08)), ersa::MoveOutcome::Reached);
  double worst_low = 0;
  for (const auto& p : path)
    if (p.z() < 0.08 + 0.04 - 0.002) worst_low = std::max(worst_low, std::hypot(p.x() - 0.30, p.y() + 0.30));
  EXPECT_LT(worst_low, 1.5e-3);
}

TEST(CellRobotPort, UnreachableDoesNotMoveAndWaitAdvancesTime) {
  task::Scenario s = study_scenario();
  s.arrivals.sequence.clear();
  auto w = make_world(s);
  world::CellRobotPort port(*w);
  const Eigen::Vector3d p0 = w->X_world_tcp().translation();
  EXPECT_EQ(port.move_to(down(1.5, 0.0, 0.3)), ersa::MoveOutcome::Unreachable);
  EXPECT_LT((w->X_world_tcp().translation() - p0).norm(), 1e-4);
  const double t0 = port.now();
  port.wait(0.25);
  EXPECT_NEAR(port.now() - t0, 0.25, 1e-9);
}

TEST(CellRobotPort, ClosesOnAnObjectAndGroundTruthSeesIt) {
  task::Scenario s = study_scenario();
  s.arrivals.sequence = {"place"};
  s.arrivals.position_range = {0.0, 0.0};
  s.arrivals.yaw_range = {0.0, 0.0};
  auto w = make_world(s);
  task::TaskRun task(*w, s);  // the cube arrives in the rectangle
  world::CellRobotPort port(*w);
  study::GroundTruthPerception eyes(*w);
  ASSERT_EQ(port.move_to(down(0.50, 0.05, 0.50)), ersa::MoveOutcome::Reached);
  port.wait(1.0);
  const auto seen = eyes.perceive();
  ASSERT_EQ(seen.detections.size(), 1u);
  EXPECT_EQ(seen.detections[0].object_class, "place");
  EXPECT_NEAR(seen.detections[0].X_world_object.translation().x(), 0.50, 1e-3);
  EXPECT_NEAR(seen.detections[0].symmetry_angle, M_PI / 2, 1e-12);
  ASSERT_EQ(port.move_to(down(0.50, 0.05, 0.025)), ersa::MoveOutcome::Reached);
  ASSERT_EQ(port.move_to(down(0.50, 0.05, 0.025, ersa::ToolState::Closed)), ersa::MoveOutcome::Reached);
  EXPECT_GE(w->held_object(), 0);
  ASSERT_EQ(port.move_to(down(0.50, 0.05, 0.20, ersa::ToolState::Closed)), ersa::MoveOutcome::Reached);
  EXPECT_GE(w->held_object(), 0);
  EXPECT_TRUE(eyes.perceive().detections.empty());  // the held cube is not on the table
}
