// Scenario <-> YAML. The loader checks every key it reads (unknown keys, types, ranges and the
// cell's geometry); every error names the file, line and column of the offending node.
#pragma once

#include <string>

#include "ersa/expected.hpp"
#include "world/scenario.hpp"

namespace world {

// `file_name` is used in error messages only.
ersa::Expected<Scenario> load_scenario_string(const std::string& yaml_text, const std::string& file_name);
ersa::Expected<Scenario> load_scenario_file(const std::string& path);

// The fully resolved scenario (every field, defaults included). Loading the text again gives an
// equal Scenario (doubles are written in their shortest exact form).
std::string scenario_to_yaml(const Scenario& s);

// Geometry and range checks without file positions (used by the loader, which adds them, and by
// code that builds a Scenario in C++). Returns the first problem as "field: message", or "".
std::string check_scenario(const Scenario& s, std::string* field = nullptr);

}  // namespace world
