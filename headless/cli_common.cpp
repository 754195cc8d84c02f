#include "cli_common.hpp"

#include <cstdio>
#include <fstream>
#include <iostream>

namespace ersa::cli {

std::vector<CommandRegistration>& command_registry() {
  static std::vector<CommandRegistration> registry;
  return registry;
}

bool write_file_atomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out || !(out << text) || !out.flush()) {
      std::cerr << "ersa: cannot write " << path << "\n";
      return false;
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::cerr << "ersa: cannot write " << path << " (rename failed)\n";
    return false;
  }
  return true;
}

}  // namespace ersa::cli
