// The version and the commit the binary was built from (cmake/write_commit.cmake).
#include "cli_common.hpp"
#include "ersa_commit.hpp"

namespace ersa::cli {
std::string version_text() { return std::string("ersa ") + ERSA_VERSION + " (commit " + ERSA_COMMIT + ")"; }
}  // namespace ersa::cli
