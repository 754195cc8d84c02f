// PAC-U-style programming level (0-5) of one programming session. THE PROJECT'S OWN ASSUMPTION:
// MINERIC's exact PAC-U levels are not public; the default rubric is DESIGN.md's and is
// documented in docs/scoring.md; scenarios/rubric.yaml is the file form.
#pragma once

#include <string>
#include <vector>

#include "ersa/expected.hpp"

namespace study {

enum class ProgramQuality { None, Partial, Correct };  // from the task checker on the test schedule

struct RubricLevel {
  int level = 0;
  ProgramQuality program = ProgramQuality::None;
  int max_hints = -1;  // -1: any number
};

struct Rubric {
  std::string label = "project's own assumption: MINERIC's exact PAC-U levels are not public";
  std::vector<RubricLevel> levels;  // tried in order; the first that fits gives the level
  static Rubric default_rubric();
};

ersa::Expected<Rubric> load_rubric_file(const std::string& path);
ersa::Expected<Rubric> load_rubric_string(const std::string& yaml, const std::string& file_name);

struct PacuInput {
  ProgramQuality program = ProgramQuality::None;
  int hints = 0;
  int self_corrections = 0;  // undo-based; reported, not part of the default level
};

// The level, or 0 when no rubric row fits.
int pacu_level(const Rubric& rubric, const PacuInput& in);

const char* to_string(ProgramQuality q);

}  // namespace study
