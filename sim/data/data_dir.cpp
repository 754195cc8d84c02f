#include "data/data_dir.hpp"

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace ersa::data {
namespace fs = std::filesystem;
namespace {

bool is_data_dir(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p / "assets", ec) && fs::is_directory(p / "scenarios", ec);
}

std::string find_root() {
  if (const char* env = std::getenv("ERSA_DATA_DIR"); env && *env) {
    if (!is_data_dir(env))
      throw std::runtime_error(std::string("ERSA_DATA_DIR=") + env + " is not an ersa data directory (needs assets/ and scenarios/)");
    return fs::absolute(env).lexically_normal().string();
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    for (fs::path dir = exe.parent_path(); !dir.empty(); dir = dir.parent_path()) {
      if (is_data_dir(dir / "share" / "ersa")) return (dir / "share" / "ersa").lexically_normal().string();
      if (dir == dir.root_path()) break;
    }
  }
  throw std::runtime_error("cannot find the ersa data directory: set ERSA_DATA_DIR, or run an ersa built or installed "
                           "with its share/ersa (searched upwards from " + exe.string() + ")");
}

}  // namespace

const std::string& root() {
  static const std::string r = find_root();
  return r;
}

std::string path(std::string_view relative) {
  const fs::path p(relative);
  if (p.is_absolute()) return p.string();
  return (fs::path(root()) / p).lexically_normal().string();
}

}  // namespace ersa::data
