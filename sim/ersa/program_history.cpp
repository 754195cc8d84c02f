#include "ersa/program_history.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "ersa/json_fields.hpp"
#include "ersa/program_json.hpp"

namespace ersa {

bool add_program_version(std::vector<ProgramVersion>& history, double t, const Program& program) {
  if (!history.empty() && program_to_json(history.back().program) == program_to_json(program)) return false;
  history.push_back({t, program});
  return true;
}

std::string program_version_line(const ProgramVersion& v) {
  nlohmann::ordered_json j;
  j["t"] = v.t;
  j["program"] = nlohmann::ordered_json::parse(program_to_json(v.program));
  return j.dump();
}

Expected<std::vector<ProgramVersion>> parse_program_history(std::string_view text, const std::string& source) {
  if (text.size() > kMaxProgramHistoryBytes)
    return make_error(source + ": " + std::to_string(text.size()) + " bytes exceed the limit of " + std::to_string(kMaxProgramHistoryBytes) +
                      " bytes of a program-versions file");
  std::vector<ProgramVersion> out;
  std::size_t line = 0, start = 0;
  while (start < text.size()) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    const std::string_view s = text.substr(start, end - start);
    start = end + 1;
    ++line;
    if (s.empty()) continue;
    const std::string at = source + ":" + std::to_string(line) + ": ";
    if (out.size() >= kMaxProgramVersions)
      return make_error(at + "more than " + std::to_string(kMaxProgramVersions) + " versions (the limit)");
    if (json_fields::json_depth_exceeded(s) != std::string::npos)
      return make_error(at + "arrays/objects nested deeper than " + std::to_string(json_fields::kMaxJsonDepth) + " levels");
    const auto j = nlohmann::json::parse(s, nullptr, false);
    if (j.is_discarded() || !j.is_object()) return make_error(at + "not a JSON object");
    for (const auto& [key, value] : j.items())
      if (key != "t" && key != "program") return make_error(at + key + ": unknown field (expected t and program)");
    const auto t = j.find("t");
    if (t == j.end() || !t->is_number() || !std::isfinite(t->get<double>())) return make_error(at + "t: expected a number of seconds");
    if (!out.empty() && t->get<double>() < out.back().t) return make_error(at + "t: before the previous version's");
    const auto p = j.find("program");
    if (p == j.end() || !p->is_object()) return make_error(at + "program: expected a program (JSON object)");
    auto program = parse_program_json(p->dump(), at + "program");
    if (!program) return program.error();
    out.push_back({t->get<double>(), std::move(*program)});
  }
  return out;
}

Expected<std::vector<ProgramVersion>> read_program_history_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return make_error(path + ": cannot open file (the program's versions)");
  in.seekg(0, std::ios::end);
  const auto size = in.tellg();
  if (size < 0) return make_error(path + ": read error");
  if (std::size_t(size) > kMaxProgramHistoryBytes)
    return make_error(path + ": " + std::to_string(std::size_t(size)) + " bytes exceed the limit of " +
                      std::to_string(kMaxProgramHistoryBytes) + " bytes of a program-versions file");
  in.seekg(0);
  std::string text(std::size_t(size), '\0');
  if (!in.read(text.data(), size)) return make_error(path + ": read error");
  return parse_program_history(text, path);
}

std::size_t version_at(const std::vector<ProgramVersion>& history, double t) {
  auto it = std::upper_bound(history.begin(), history.end(), t, [](double x, const ProgramVersion& v) { return x < v.t; });
  return it == history.begin() ? 0 : std::size_t(it - history.begin()) - 1;
}

}  // namespace ersa
