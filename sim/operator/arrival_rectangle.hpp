// Where the participant and the researcher take an object to be "in the arrival rectangle", and
// which objects the researcher takes out of it when a case needs an object of one class. Free
// functions over the scenario's rectangle and the world's object list, so they are tested on
// constructed situations (tests/operator/test_arrival_rectangle.cpp) as well as in sessions.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "task/scenario.hpp"
#include "world/world.hpp"

namespace ersa::op {

// |offset| of p from the rectangle's centre along the rectangle's own x and y.
Eigen::Vector2d rectangle_local_abs(const world::FixtureConfig& r, const Eigen::Vector3d& p_world);

// The object's centre inside the outline.
bool inside_rectangle(const world::FixtureConfig& r, const Eigen::Vector3d& p_world);

// Ids of the objects resting in the rectangle (centre inside, lower than kRestingHeight_m) whose
// class is not `keep` and that the gripper does not hold (`held_id`, -1 none): what the researcher
// takes away so that the attendant brings the next object.
inline constexpr double kRestingHeight_m = 0.06;
std::vector<int> objects_to_take_away(const world::FixtureConfig& r, const std::vector<world::ObjectState>& objects,
                                      const std::string& keep, int held_id);

}  // namespace ersa::op
