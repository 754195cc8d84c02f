// Shared conventions of every subcommand: exit codes, registration and file output.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace ersa::cli {

// 0 success, 1 the input was judged and found wanting, 2 bad usage or unreadable input.
inline constexpr int kExitOk = 0;
inline constexpr int kExitInvalid = 1;
inline constexpr int kExitUsage = 2;

// A subcommand adds itself to the root app and sets `run` to what executes it after parsing.
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

using AddCommand = void (*)(CLI::App& root, Command& cmd);

// Subcommands in --help order (smaller first).
struct CommandRegistration {
  int order;
  AddCommand add;
};
std::vector<CommandRegistration>& command_registry();

struct CommandRegistrar {
  CommandRegistrar(int order, AddCommand add) { command_registry().push_back({order, add}); }
};

// In a cmd_*.cpp: ERSA_REGISTER_COMMAND(30, add_snapshot);
#define ERSA_REGISTER_COMMAND(order, fn) \
  static const ::ersa::cli::CommandRegistrar ersa_register_##fn(order, &fn)

// --set KEY=VALUE (repeatable): overrides any setting of the run configuration
// (study/configuration.hpp), e.g. --set system.recognizer.pin_min_depth_m=0.02 --set physics.dt=0.002.
void add_set_option(CLI::App* app, std::vector<std::string>& overrides);

// --motion HZ (run, teach, train): DIR/motion.jsonl for `ersa replay DIR` (docs/formats/motion.md);
// not given: nothing recorded. `what` says what is recorded ("the run", "the session").
void add_motion_option(CLI::App* app, std::optional<double>& hz, const std::string& what);
// Empty when hz is not given or within [0.1, 1000] Hz, else the message naming --motion (checked
// by the command, not by CLI11's range, which lets NaN through).
std::string motion_rate_error(const std::optional<double>& hz);

// The binary each stage of a study or calibration runs: this very process's (/proc/self/exe, which
// stays valid when the file is rebuilt or deleted during a long study, so every participant runs
// the same code); ERSA_STUDY_EXE overrides it (tests: a stand-in participant).
std::string participant_exe();

// "ersa 0.1.0 (commit 0123456789ab)": what `--version` prints and a study's version.txt holds
// (headless/version.cpp; the commit is the source tree's at build time, "-dirty" with changes).
std::string version_text();

// Writes text to path atomically (temporary file + rename); returns false with a message on stderr.
bool write_file_atomic(const std::string& path, const std::string& text);

}  // namespace ersa::cli
