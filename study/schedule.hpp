// Test schedules: which objects arrive (and how the crosses are occupied at the start), applied
// onto a scenario. File format (YAML, version 1; docs/running.md):
//   version: 1
//   sequence: [dip, place, ...]      # arrival classes in order (required)
//   occupied: [0, 2]                 # crosses occupied at the start (optional)
//   position_range: [0.02, 0.02]     # optional, as in the scenario's arrivals section
//   yaw_range: [-0.3, 0.3]           # optional
//   seed: 1                          # optional: the scenario's random_seed
#pragma once

#include <string>

#include "ersa/expected.hpp"
#include "task/scenario.hpp"

namespace study {

ersa::Expected<bool> apply_schedule_string(task::Scenario& s, const std::string& yaml, const std::string& file_name);
ersa::Expected<bool> apply_schedule_file(task::Scenario& s, const std::string& path);
// "dip,place,dip": the arrival sequence in list mode.
ersa::Expected<bool> apply_arrival_list(task::Scenario& s, const std::string& comma_separated);

}  // namespace study
