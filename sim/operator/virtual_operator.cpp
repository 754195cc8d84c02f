#include "operator/virtual_operator.hpp"

#include <stdexcept>

#include "operator/plan_places.hpp"
#include "operator/teaching_session.hpp"
#include "robot/robot_model.hpp"
#include "world/world.hpp"

namespace ersa::op {

task::Scenario teaching_scenario(const task::Scenario& scenario, const Plan& plan) {
  task::Scenario s = scenario;
  if (plan.occupied_crosses.empty()) return s;
  world::FixtureConfig* marks = nullptr;
  for (auto& f : s.fixtures)
    if (f.name == plan.setup_marks && f.kind == world::FixtureKind::Marks) marks = &f;
  if (!marks) throw std::runtime_error("plan setup: scenario '" + s.name + "' has no marks fixture '" + plan.setup_marks + "'");
  for (int c : plan.occupied_crosses) {
    bool have = false;
    for (int o : marks->occupied) have = have || o == c;
    if (!have) marks->occupied.push_back(c);
  }
  return s;
}

Eigen::Isometry3d X_world_base(const task::Scenario& s) { return world::pose_of(s.robot.base); }

CompareTolerance reference_comparison_tolerance() {
  CompareTolerance tol;
  tol.position_m = 0.02;
  tol.angle_rad = 0.15;
  tol.heading_rad = kHeading;
  tol.world_fixed_positions_only = true;
  return tol;
}

Expected<TeachResult> teach(const task::Scenario& scenario, const Plan& plan, const Profile& profile,
                            const TeachOptions& options) {
  try {
    // A layout the plan cannot reach is said before the session starts, naming the place.
    const auto model = robot::RobotModel::load(world::resolve_urdf_path(scenario));
    const ReachCheck reach = check_plan_reachable(plan, teaching_scenario(scenario, plan), model,
                                                  options.plan_file.empty() ? "plan" : options.plan_file);
    if (!reach.ok) return Error{reach.message};
    TeachingSession s(scenario, plan, profile, options);
    return s.run();
  } catch (const std::exception& e) {
    return Error{e.what()};
  }
}

}  // namespace ersa::op
