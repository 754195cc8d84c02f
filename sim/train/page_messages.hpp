// Messages to the training page that a live session and a replay both send (docs/training.md,
// "Protocol"): the scene's meshes once per connection, the drawables of a state, and the program
// diagram as SVG (Graphviz's dot).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace ersa::cell {
class WorldScene;
}

namespace ersa::train {

double round4(double v);
// {"type":"scene", meshes, static_count, robot_count}
std::string scene_message(const cell::WorldScene& scene);
// The "d" array of a state message: per drawable [mesh, x y z, qx qy qz qw, sx sy sz, r g b a].
nlohmann::json drawables_json(const cell::WorldScene& scene);
// `dot -Tsvg` of the text (written to tmp_path first); empty when Graphviz is missing or fails.
std::string dot_to_svg(const std::string& dot_text, const std::string& tmp_path);

}  // namespace ersa::train
