// Graphviz DOT of a Program, drawn the way the paper's Fig. 2 does: edges labelled with input and
// update, one colour per update kind.
#pragma once

#include <string>

#include "ersa/program.hpp"

namespace ersa {

std::string program_to_dot(const Program& program);

// Colour used for an update kind (also in the legend).
const char* update_colour(UpdateKind kind);

}  // namespace ersa
