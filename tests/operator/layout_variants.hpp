// Generated layout variants of the study cell: the container, the crosses and the
// arrival rectangle each moved by several cm in each direction, and a turned rectangle. Shared by
// the acceptance test (a few) and bench/operator_bench --layouts (all).
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "task/scenario.hpp"

namespace ersa::op::test {

struct LayoutVariant {
  std::string name;
  task::Scenario scenario;
};

inline std::vector<LayoutVariant> layout_variants(const task::Scenario& base, double step = 0.05) {
  std::vector<LayoutVariant> out;
  const double d[4][2] = {{step, 0}, {-step, 0}, {0, step}, {0, -step}};
  const char* dir[4] = {"+x", "-x", "+y", "-y"};
  for (int k = 0; k < 4; ++k) {
    LayoutVariant v{std::string("container ") + dir[k], base};
    v.scenario.fixture("container").center[0] += d[k][0];
    v.scenario.fixture("container").center[1] += d[k][1];
    out.push_back(v);
  }
  for (int k = 0; k < 4; ++k) {
    LayoutVariant v{std::string("crosses ") + dir[k], base};
    for (auto& c : v.scenario.fixture("crosses").positions) c[0] += d[k][0], c[1] += d[k][1];
    out.push_back(v);
  }
  for (int k = 0; k < 4; ++k) {
    LayoutVariant v{std::string("rectangle ") + dir[k], base};
    v.scenario.fixture("rectangle").center[0] += d[k][0];
    v.scenario.fixture("rectangle").center[1] += d[k][1];
    out.push_back(v);
  }
  LayoutVariant r{"rectangle turned 0.4 rad", base};
  r.scenario.fixture("rectangle").yaw = 0.4;
  out.push_back(r);
  LayoutVariant all{"all moved, rectangle turned", base};
  all.scenario.fixture("container").center[0] -= step, all.scenario.fixture("container").center[1] += step;
  for (auto& c : all.scenario.fixture("crosses").positions) c[0] += step;
  all.scenario.fixture("rectangle").center[0] -= step;
  all.scenario.fixture("rectangle").yaw = -0.3;
  out.push_back(all);
  return out;
}

}  // namespace ersa::op::test
