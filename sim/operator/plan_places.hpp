// The places of a teaching plan resolved against a scenario's layout: every place but
// {world: ...} is relative to one of the scenario's fixtures (by name), the table
// or to the object that arrived, so the shipped plan teaches any reachable layout. Also the
// check, before a session starts, that every place can be reached with the gripper pointing down.
#pragma once

#include <Eigen/Geometry>
#include <string>

#include "ersa/expected.hpp"
#include "operator/plan.hpp"
#include "robot/robot_model.hpp"
#include "task/scenario.hpp"

namespace ersa::op {

// The TCP position of `place` in the world. X_world_object: the object the case is about (its
// pose when the case started); used only by Frame::Object.
Eigen::Vector3d resolve_place(const PlaceRef& place, const task::Scenario& scenario,
                              const Eigen::Isometry3d& X_world_object = Eigen::Isometry3d::Identity());

// The arrival area's frame (arrivals.area): origin at its centre on the table top, x along its first side.
Eigen::Isometry3d X_world_rectangle(const task::Scenario& scenario);

struct ReachCheck {
  bool ok = true;
  std::string message;  // the first place out of reach: plan file line, step, place, position
};

// Every place of the plan (home, each step's place, object places for objects anywhere in the
// arrival rectangle) reachable with the gripper pointing down in the participant's heading,
// elbow up, with the robot base of the scenario.
ReachCheck check_plan_reachable(const Plan& plan, const task::Scenario& scenario, const robot::RobotModel& model,
                                const std::string& plan_file = "plan");

}  // namespace ersa::op
