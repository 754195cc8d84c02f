// The one CSV reader of the project (ersa convert's joint and button files, questionnaire
// answers): comma-separated, optional double quotes around a cell, '#' comment lines and blank
// lines skipped; every cell keeps its line and column so that errors can name them.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "ersa/expected.hpp"

namespace ersa::csv {

struct Cell {
  std::string text;
  int col = 0;  // 1-based character column of the cell's first character
};
struct Row {
  int line = 0;
  std::vector<Cell> cells;
};

// Splits text into rows of trimmed cells; "NAME:LINE:COL: ..." errors (an unterminated quote, text
// after a closing quote, more than max_rows rows).
Expected<std::vector<Row>> split(const std::string& text, const std::string& name, std::size_t max_rows);
// A finite number written in full (a leading '+' allowed), or nothing.
std::optional<double> parse_number(const std::string& s);

}  // namespace ersa::csv
