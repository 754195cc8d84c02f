// Program JSON format v1 (docs/formats/program.md, schema docs/program.schema.json).
#pragma once

#include <cstddef>
#include <string>

#include "ersa/expected.hpp"
#include "ersa/program.hpp"

namespace ersa {

inline constexpr int kProgramFormatVersion = 1;

// Limits of the reader (docs/formats/program.md#limits; the schema says the same): a program asking
// for more is refused (exit 2) naming the field and the limit, before anything is allocated for it.
inline constexpr int kMaxProgramVariables = 100;
inline constexpr int kMaxProgramStates = 1000;
inline constexpr int kMaxProgramInputs = 100;
inline constexpr int kMaxInputConditions = 100;
inline constexpr int kMaxProgramTransitions = 10000;
inline constexpr std::size_t kMaxProgramBytes = 64u << 20;  // 64 MiB of JSON text

// Parses a program. Errors name `source` and the line (syntax) or JSON path (content).
// State references that do not resolve are kept (index -1) for the validator to report.
Expected<Program> parse_program_json(const std::string& text, const std::string& source = "<string>");
Expected<Program> load_program_file(const std::string& path);

std::string program_to_json(const Program& program);
// Writes via a temporary file and rename, so an existing file is never left half-written.
Expected<bool> save_program_file(const Program& program, const std::string& path);

}  // namespace ersa
