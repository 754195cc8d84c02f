#include <cstdlib>
#include "cli_common.hpp"

#include <sstream>

#include <cstdio>
#include <fstream>
#include <iostream>

namespace ersa::cli {

std::vector<CommandRegistration>& command_registry() {
  static std::vector<CommandRegistration> registry;
  return registry;
}

void add_set_option(CLI::App* app, std::vector<std::string>& overrides) {
  app->add_option("--set", overrides,
                  "override a setting, KEY=VALUE (repeatable): KEY a dotted path of the configuration as printed by "
                  "'ersa config', e.g. system.recognizer.pin_min_depth_m=0.02 or physics.dt=0.002")
      ->type_name("KEY=VALUE");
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

void add_motion_option(CLI::App* app, std::optional<double>& hz, const std::string& what) {
  app->add_option("--motion", hz,
                  "write DIR/motion.jsonl: the joint trajectory, gripper and object poses of " + what +
                      " at this rate (Hz of simulated time, e.g. 25) for `ersa replay DIR` (docs/formats/motion.md)");
}

std::string motion_rate_error(const std::optional<double>& hz) {
  if (!hz || (*hz >= 0.1 && *hz <= 1000.0)) return {};
  std::ostringstream os;
  os << "--motion: expected a rate in [0.1, 1000] Hz, got " << *hz;
  return os.str();
}

std::string participant_exe() {
  if (const char* e = std::getenv("ERSA_STUDY_EXE")) return e;
  return "/proc/self/exe";
}

}  // namespace ersa::cli
