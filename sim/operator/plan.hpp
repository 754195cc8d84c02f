// A teaching plan (docs/formats/plan.md): what a competent participant intends for a scenario,
// in named places and the programming commands, case by case as objects arrive.
#pragma once

#include <Eigen/Core>
#include <array>
#include <utility>
#include <optional>
#include <string>
#include <vector>

#include "ersa/expected.hpp"

namespace ersa::op {

// Where the hand puts the TCP (gripper pointing down). Every frame but World follows the
// scenario's layout; resolved against a scenario in operator/plan_places.hpp.
struct PlaceRef {
  enum class Frame { World, Object, Cross, Container, Rectangle, Table };
  Frame frame = Frame::World;
  // World: position. Object: offset from the object's centre. Container: offset from the centre
  // of its rim opening (z = 0 at the rim). Rectangle: offset in the arrival rectangle's own frame
  // (turns with its yaw) from its centre on the table top. Table: offset from the table top's centre.
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
  int cross = -1;                                 // Cross: index (0 = rightmost); xyz.z() is the height
  int line = 0;                                   // in the plan file, for messages
};

enum class Action { AbsoluteMove, RelativeMove, ObjectMove, Save, Restore, Gripper, Link, Branch, Guide };
const char* to_string(Action a);
constexpr auto enum_table(Action) {
  return std::array{std::pair{Action::AbsoluteMove, "absolute_move"}, std::pair{Action::RelativeMove, "relative_move"},
                    std::pair{Action::ObjectMove, "object_move"},     std::pair{Action::Save, "save"},
                    std::pair{Action::Restore, "restore"},            std::pair{Action::Gripper, "gripper"},
                    std::pair{Action::Link, "link"},                  std::pair{Action::Branch, "branch"},
                    std::pair{Action::Guide, "guide"}};
}

struct PlanStep {
  Action action = Action::Guide;
  std::string label;                 // the state this step creates (or the input a branch adds)
  std::optional<PlaceRef> at;        // where to guide the arm first
  std::string link_to;               // Link: label of the target state
  bool align_object = false;         // turn the gripper to the object's (folded) yaw
  std::string expect;                // Branch: "new_input" (a new sigma) or "s0"
  int line = 0;                      // in the plan file, for messages
  // Link: the loop body's second iteration, for participants who demonstrate loops twice
  // (profile `loops: demonstrate_twice`); its steps create no labelled state.
  std::vector<PlanStep> demonstrate;
};

struct PlanCase {
  std::string name;
  std::string when_state;  // teach when a run is stuck in this state ("start": at the beginning)
  std::string sees;        // ... with an object of this class in the arrival rectangle
  std::vector<PlanStep> steps;
};

struct Plan {
  std::string scenario;
  Eigen::Vector3d home{0.40, 0.0, 0.60};
  PlaceRef home_place{PlaceRef::Frame::World, {0.40, 0.0, 0.60}};  // `home` as a place (either form)
  std::vector<int> occupied_crosses;  // researcher's setup before the session
  // Crosses the researcher occupies just before a loop is demonstrated twice (the second
  // iteration must see what the first saw) and clears once that case is taught.
  std::vector<int> demonstration_crosses;
  double link_circle_height = 0.01;   // the circle is drawn this far above the target's place
  double max_session_time_s = 1800;
  std::vector<PlanCase> cases;
};

Expected<Plan> load_plan_file(const std::string& path);
Expected<Plan> load_plan_string(const std::string& text, const std::string& file_name);
// Default plan of a scenario file: NAME.plan.yaml beside NAME.yaml when it exists, else the
// shipped plan (ersa::data::path("scenarios/dip_or_place.plan.yaml")), whose places follow the layout.
std::string plan_path_for_scenario(const std::string& scenario_path);
std::string shipped_plan_path();

}  // namespace ersa::op
