// The task of a scenario in words: its fixtures, its roles with the rule each follows and the
// classes that have it, and the registered rule kinds (`ersa config --task`, docs/tasks.md).
#pragma once

#include <string>

#include "task/scenario.hpp"

namespace task {

std::string describe_task(const Scenario& s);
// Every registered rule kind: name, fixture kind, parameters, judge and attendant.
std::string describe_role_kinds();

}  // namespace task
