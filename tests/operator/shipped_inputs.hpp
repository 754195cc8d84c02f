// The shipped study inputs the operator's tests start from (scenario, plan, profiles), loaded or
// the test stops with the loader's message.
#pragma once

#include <stdexcept>
#include <string>

#include "ersa_source_dir.hpp"
#include "operator/plan.hpp"
#include "operator/profile.hpp"
#include "operator/virtual_operator.hpp"
#include "task/scenario_yaml.hpp"

namespace ersa::op::test {

inline task::Scenario study_scenario() {
  auto s = task::load_scenario_file(std::string(ERSA_SOURCE_DIR) + "/scenarios/dip_or_place.yaml");
  if (!s) throw std::runtime_error(s.error().message);
  return *s;
}

inline Plan shipped_plan() {
  auto p = load_plan_file(shipped_plan_path());
  if (!p) throw std::runtime_error(p.error().message);
  return *p;
}

inline Profile shipped_profile(const std::string& name) {
  auto p = load_profile_file(profile_path(name));
  if (!p) throw std::runtime_error(p.error().message);
  return *p;
}

// A session's teach.json notes on one line, for failure messages.
inline std::string notes_of(const TeachStats& s) {
  std::string n;
  for (const auto& x : s.notes) n += x + "; ";
  return n;
}

}  // namespace ersa::op::test
