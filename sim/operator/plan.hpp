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
#include "ersa/feedback.hpp"

namespace ersa::op {

// Where the hand puts the TCP (gripper pointing down). Every frame but World follows the
// scenario's layout; resolved against a scenario in operator/plan_places.hpp.
struct PlaceRef {
  enum class Frame { World, Object, Table, Fixture };
  Frame frame = Frame::World;
  // World: position. Object: offset from the object's centre. Table: offset from the table top's
  // centre. Fixture: by the kind of the scenario's fixture `fixture` (plan_places.hpp): an area's
  // own frame (turns with its yaw) from its centre on the table top; a container's rim opening
  // (z = 0 at the rim); a marks fixture's mark `mark` (xyz.z() is the height above it).
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
  std::string fixture;                            // Fixture: its scenario name
  int mark = -1;                                  // Fixture of kind marks: the mark's index (0 first); else -1
  int line = 0;                                   // in the plan file, for messages
};

// What a plan step does: one of the programmer's commands, or guiding only.
enum class Action { AbsoluteMove, RelativeMove, ObjectMove, Save, Restore, Gripper, Link, Branch, Guide };
constexpr std::optional<CommandKind> command_of(Action a) {
  switch (a) {
    case Action::AbsoluteMove: return CommandKind::AbsoluteMove;
    case Action::RelativeMove: return CommandKind::RelativeMove;
    case Action::ObjectMove: return CommandKind::ObjectRelativeMove;
    case Action::Save: return CommandKind::Save;
    case Action::Restore: return CommandKind::Restore;
    case Action::Gripper: return CommandKind::Gripper;
    case Action::Link: return CommandKind::Link;
    case Action::Branch: return CommandKind::Branch;
    case Action::Guide: return std::nullopt;
  }
  return std::nullopt;
}
const char* to_string(Action a);
// The plan file's `do` words: the command's own name (ersa/feedback.hpp), but object_move for the
// object-relative move, and guide.
constexpr auto enum_table(Action) {
  constexpr Action all[] = {Action::AbsoluteMove, Action::RelativeMove, Action::ObjectMove, Action::Save, Action::Restore,
                            Action::Gripper,      Action::Link,         Action::Branch,     Action::Guide};
  std::array<std::pair<Action, const char*>, std::size(all)> t{};
  for (std::size_t i = 0; i < t.size(); ++i) {
    const char* name = all[i] == Action::ObjectMove ? "object_move" : "guide";
    if (const auto k = command_of(all[i]); k && all[i] != Action::ObjectMove)
      for (const CommandNames& c : kCommands)
        if (c.kind == *k) name = c.name;
    t[i] = {all[i], name};
  }
  return t;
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
  PlaceRef home_place{PlaceRef::Frame::World, {0.40, 0.0, 0.60}, "", -1, 0};  // where a session starts (resolve_place)
  std::string setup_marks = "crosses"; // the marks fixture the setup's lists refer to
  std::vector<int> occupied_crosses;  // researcher's setup before the session (marks of setup_marks)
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
