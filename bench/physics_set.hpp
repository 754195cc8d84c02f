// --set physics.KEY=VALUE for the speed benchmarks, through the physics settings' declarations
// (the same reader as the run configuration's --set): any physics setting, typed and range-checked.
#pragma once

#include <iostream>
#include <string>

#include "config/fields_yaml.hpp"
#include "world/scenario.hpp"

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
