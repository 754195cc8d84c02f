#include "ersa/csv.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

namespace ersa::csv {

namespace {
std::string trim(std::string_view s) {
  std::size_t a = 0, b = s.size();
  while (a < b && (s[a] == ' ' || s[a] == '\t' || s[a] == '\r')) ++a;
  while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t' || s[b - 1] == '\r')) --b;
  return std::string(s.substr(a, b - a));
}

}  // namespace

// Comma-separated, optional double quotes around a cell, '#' comment lines and blank lines skipped.
Expected<std::vector<Row>> split(const std::string& text, const std::string& name, std::size_t max_rows) {
  std::vector<Row> rows;
  std::istringstream in(text);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    if (rows.size() >= max_rows) return make_error(name + ":" + std::to_string(n) + ": more than " + std::to_string(max_rows) + " rows");
    Row r;
    r.line = n;
    std::size_t i = 0;
    while (true) {
      Cell c;
      c.col = static_cast<int>(i) + 1;
      std::string v;
      std::size_t j = i;
      while (j < line.size() && (line[j] == ' ' || line[j] == '\t')) ++j;
      if (j < line.size() && line[j] == '"') {
        ++j;
        while (j < line.size() && line[j] != '"') v.push_back(line[j++]);
        if (j >= line.size()) return make_error(name + ":" + std::to_string(n) + ":" + std::to_string(c.col) + ": unterminated quote");
        ++j;
        while (j < line.size() && line[j] != ',') {
          if (line[j] != ' ' && line[j] != '\t' && line[j] != '\r')
            return make_error(name + ":" + std::to_string(n) + ":" + std::to_string(j + 1) + ": text after a closing quote");
          ++j;
        }
      } else {
        while (j < line.size() && line[j] != ',') v.push_back(line[j++]);
      }
      c.text = trim(v);
      r.cells.push_back(std::move(c));
      if (j >= line.size()) break;
      i = j + 1;
    }
    rows.push_back(std::move(r));
  }
  return rows;
}

std::optional<double> parse_number(const std::string& s) {
  double v = 0;
  const char* b = s.data();
  const char* e = s.data() + s.size();
  if (b != e && *b == '+') ++b;
  auto [p, ec] = std::from_chars(b, e, v);
  if (ec != std::errc() || p != e || !std::isfinite(v)) return std::nullopt;
  return v;
}

}  // namespace ersa::csv
