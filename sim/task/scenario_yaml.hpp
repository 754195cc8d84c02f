// Scenario <-> YAML, through the field declarations in scenario.hpp (the cell's in
// world/scenario.hpp, the task's here). The loader checks every key
// (unknown keys, types, ranges and the cell's geometry); every error names the file, line and
// column of the offending node. A top-level `system:` section is left to the run configuration
// (study/configuration.hpp), which reads both.
#pragma once

#include <string>

#include "ersa/expected.hpp"
#include "task/scenario.hpp"

namespace ersa::config {
class YamlReader;
}
namespace YAML {
class Node;
}

namespace task {

// The pieces of the loader, for readers of files that embed a scenario (study/configuration.hpp):
// reads every declared field (errors name file:line:col), then checks how fields relate.
// read_scenario returns whether the file gave the study cell's fixtures in the older sections
// (arrival_rectangle, container, crosses: scenario_legacy.hpp); the check then names them.
bool read_scenario(ersa::config::YamlReader& reader, const YAML::Node& root, Scenario& out);
void check_scenario_or_throw(ersa::config::YamlReader& reader, const Scenario& s, bool legacy_sections = false);

// `file_name` is used in error messages only.
ersa::Expected<Scenario> load_scenario_string(const std::string& yaml_text, const std::string& file_name);
ersa::Expected<Scenario> load_scenario_file(const std::string& path);

// The fully resolved scenario (every field, defaults included). Loading the text again gives an
// equal Scenario (doubles are written in their shortest exact form).
std::string scenario_to_yaml(const Scenario& s);

// A --set path that names a fixture or a role by its name (`fixtures.container.rim_height`,
// `roles.dip.depth`) or by the study cell's older sections (`container.dip_depth`,
// `crosses.occupied`, `arrival_rectangle.yaw`) as the indexed path the reader takes
// (`fixtures[2].rim_height`); any other path unchanged.
std::string indexed_path(const Scenario& s, const std::string& path);

// Geometry and range checks without file positions (used by the loader, which adds them, and by
// code that builds a Scenario in C++). Returns the first problem as "field: message", or "".
std::string check_scenario(const Scenario& s, std::string* field = nullptr);

}  // namespace task
