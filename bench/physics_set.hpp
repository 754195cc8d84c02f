// --set physics.KEY=VALUE for the speed benchmarks, through the physics settings' declarations
// (the same reader as the run configuration's --set): any physics setting, typed and range-checked.
#pragma once

#include <cstdio>
#include <iostream>
#include <string>

#include "config/fields_yaml.hpp"
#include "task/scenario.hpp"
#include "world/stepping.hpp"

inline bool set_physics(world::PhysicsConfig& p, const std::string& kv) {
  const auto eq = kv.find('=');
  if (eq == std::string::npos) return false;
  std::string key = kv.substr(0, eq);
  if (key.rfind("physics.", 0) == 0) key = key.substr(8);
  try {
    ersa::config::YamlReader r("--set " + kv);
    r.read_path(p, key, YAML::Load(kv.substr(eq + 1)));
    return true;
  } catch (const std::exception& e) {  // ConfigError, or a YAML syntax error in the value
    std::cerr << e.what() << "\n";
    return false;
  }
}

// The speed settings measured in docs/performance.md, the shipped scenario's stepping: quiet time
// (sleeping, skipping), solver effort (early stop on the residual; while the arm touches nothing,
// fewer iterations and steps of 2 dt) and the grasp lock.
inline void speed_settings(world::PhysicsConfig& p) {
  p.grasp_lock = true;
  p.object_sleeping = true;
  p.skip_quiet = true;
  p.solver_residual = 1e-10;
  p.free_solver_iterations = 10;
  p.free_step_factor = 2;
}

// The reference stepping: what the speed settings are compared with, whatever the shipped scenario says.
inline void reference_settings(world::PhysicsConfig& p) { world::use_reference_stepping(p); }

inline std::string describe_speed(const world::PhysicsConfig& p) {
  char buf[320];
  std::snprintf(buf, sizeof buf, "solver_iterations %d, object_sleeping %d, skip_quiet %d, solver_residual %.3g, free_solver_iterations %d, free_step_factor %d, grasp_lock %d",
                p.solver_iterations, int(p.object_sleeping), int(p.skip_quiet), p.solver_residual, p.free_solver_iterations,
                p.free_step_factor, int(p.grasp_lock));
  return buf;
}
