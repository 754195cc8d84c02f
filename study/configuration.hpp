// The run configuration: the scenario (the cell) plus its `system:` section, which holds every
// setting of the programming system and of the judging that decides a result (recognizer,
// programmer, motion, perception, run limits, task checker, image check). One file sets all of
// them, `--set key=value` overrides any of them, and every output directory saves the fully
// resolved configuration as config.yaml, from which the result can be reproduced.
#pragma once

#include <string>
#include <vector>

#include "cell/cell_perception.hpp"
#include "ersa/expected.hpp"
#include "ersa/interface.hpp"
#include "ersa/programmer.hpp"
#include "ersa/recognizer.hpp"
#include "study/cell_run.hpp"
#include "study/cell_views.hpp"
#include "study/task_checker.hpp"
#include "world/cell_robot_port.hpp"
#include "task/scenario.hpp"

namespace study {

struct SystemConfig {
  ersa::RecognizerConfig recognizer;
  ersa::ProgrammerConfig programmer;
  ersa::InterfaceConfig interface;
  world::CellRobotPortConfig motion;
  ersa::cell::CellPerceptionConfig perception;
  CellRunConfig run;  // its scalar limits; motion and checker come from the fields beside it
  CheckerConfig checker;
  ImageCheckConfig image_check;

  template <class V>
  void describe(V& v) {
    v("recognizer", recognizer, {.doc = "haptic gesture recognizer thresholds (docs/gestures.md)"});
    v("programmer", programmer, {.doc = "the ERSA programmer: taught cones, link ties, warnings, RUN while programming"});
    v("interface", interface, {.doc = "which input gives each keypad command: its button or a gesture (docs/gestures.md, \"Gestures in place of buttons\")"});
    v("motion", motion, {.doc = "how the cell's robot port executes moves and gripper commands"});
    v("perception", perception, {.doc = "the wrist-camera perception: camera and detector"});
    v("run", run, {.doc = "limits of a program run in the cell (ersa run, a participant's final test)"});
    v("checker", checker, {.doc = "the task checker's definitions of a correct object"});
    v("image_check", image_check, {.doc = "the final top-camera cross-check"});
  }
};

struct RunConfiguration {
  task::Scenario scenario;
  SystemConfig system;

  // The file's layout: the scenario's fields at the top level and `system:` beside them.
  template <class V>
  void describe(V& v) {
    scenario.describe(v);
    v("system", system, {.doc = "settings of the programming system and of judging"});
  }

  // What `ersa run` uses (the motion and checker of the system section).
  CellRunConfig cell_run_config() const;
};

// Reads SCENARIO.yaml (with an optional system: section) and applies the overrides
// (`key=value`, key a dotted path such as `system.recognizer.pin_min_depth_m` or `physics.dt`,
// value YAML). Errors name the file, line and column, or the override.
ersa::Expected<RunConfiguration> load_run_configuration(const std::string& path, const std::vector<std::string>& overrides = {});
ersa::Expected<RunConfiguration> load_run_configuration_string(const std::string& text, const std::string& file_name,
                                                               const std::vector<std::string>& overrides = {});
// Applies overrides to an already loaded configuration (re-checked afterwards).
ersa::Expected<bool> apply_overrides(RunConfiguration& c, const std::vector<std::string>& overrides);

// The fully resolved configuration as YAML (loads back to an equal configuration).
std::string to_yaml(const RunConfiguration& c);
// Writes DIR/config.yaml atomically.
ersa::Expected<bool> save_configuration(const RunConfiguration& c, const std::string& dir);

// Markdown reference of every setting (docs/configuration.md).
std::string configuration_reference();

}  // namespace study
