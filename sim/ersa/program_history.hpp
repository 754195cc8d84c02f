// The program as it was after each command that changed it, in time order: what a replay draws
// at a time of a session (a transition taught and undone later is in the versions between).
// Written as DIR/programs.jsonl by `ersa teach`, `ersa train` and `ersa program`
// (docs/formats/programs.md): one line per version, {"t": seconds, "program": <program JSON>}.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "ersa/expected.hpp"
#include "ersa/program.hpp"

namespace ersa {

struct ProgramVersion {
  double t = 0.0;  // s: the time of the command that made this version (the first: the session's start)
  Program program;
};

// Limits of a history file (reading one never needs more than these).
inline constexpr std::size_t kMaxProgramVersions = 100000;
inline constexpr std::size_t kMaxProgramHistoryBytes = 256u << 20;

// Appends `program` at time t when it differs from the last version (same text of program.json
// means the same program). Returns whether it was appended.
bool add_program_version(std::vector<ProgramVersion>& history, double t, const Program& program);

// One line of programs.jsonl (no newline).
std::string program_version_line(const ProgramVersion& v);

// Reads programs.jsonl; errors name SOURCE:LINE and the field (times must not go back).
Expected<std::vector<ProgramVersion>> parse_program_history(std::string_view text, const std::string& source);
Expected<std::vector<ProgramVersion>> read_program_history_file(const std::string& path);

// The index of the version in force at time t: the last with version.t <= t (0 before the first).
std::size_t version_at(const std::vector<ProgramVersion>& history, double t);

}  // namespace ersa
