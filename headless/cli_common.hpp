// Shared conventions of every subcommand: exit codes and file output.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace ersa::cli {

// 0 success, 1 the input was judged and found wanting, 2 bad usage or unreadable input.
inline constexpr int kExitOk = 0;
inline constexpr int kExitInvalid = 1;
inline constexpr int kExitUsage = 2;

// A subcommand registers itself and sets `run` to what executes it after parsing.
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

// Writes text to path atomically (temporary file + rename); returns false with a message on stderr.
bool write_file_atomic(const std::string& path, const std::string& text);

void add_validate(CLI::App& root, Command& cmd);
void add_dot(CLI::App& root, Command& cmd);
void add_recognize(CLI::App& root, Command& cmd);

}  // namespace ersa::cli
