// Where the shipped data (assets, scenarios, the report script) are found at run time. Nothing of
// the source tree is compiled in: the data directory is, in order, $ERSA_DATA_DIR, or the first
// `share/ersa` found walking up from the running executable (an install prefix's share/ersa, or
// the one the build tree links to the sources at configure time).
#pragma once

#include <string>
#include <string_view>

namespace ersa::data {

// The data directory (absolute). Throws std::runtime_error naming what was searched when none is found.
const std::string& root();

// `relative` under the data directory (absolute paths are returned unchanged).
std::string path(std::string_view relative);

}  // namespace ersa::data
