#include "study/pacu.hpp"

#include <yaml-cpp/yaml.h>

#include <cstdio>

namespace study {

const char* to_string(ProgramQuality q) {
  switch (q) {
    case ProgramQuality::None: return "none";
    case ProgramQuality::Partial: return "partial";
    case ProgramQuality::Correct: return "correct";
  }
  return "?";
}

Rubric Rubric::default_rubric() {
  Rubric r;
  r.levels = {{5, ProgramQuality::Correct, 0}, {4, ProgramQuality::Correct, 1}, {3, ProgramQuality::Correct, 3},
              {2, ProgramQuality::Correct, -1}, {1, ProgramQuality::Partial, -1}, {0, ProgramQuality::None, -1}};
  return r;
}

int pacu_level(const Rubric& rubric, const PacuInput& in) {
  for (const auto& l : rubric.levels)
    if (l.program == in.program && (l.max_hints < 0 || in.hints <= l.max_hints)) return l.level;
  return 0;
}

namespace {
std::string where(const std::string& file, const YAML::Node& n) {
  const auto m = n.Mark();
  return file + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1) + ": ";
}
}  // namespace

ersa::Expected<Rubric> load_rubric_string(const std::string& text, const std::string& file) {
  try {
    const YAML::Node root = YAML::Load(text);
    if (!root.IsMap()) return ersa::make_error(file + ": the rubric must be a mapping");
    Rubric r;
    for (const auto& kv : root) {
      const std::string key = kv.first.as<std::string>();
      if (key == "version") {
        if (kv.second.as<int>() != 1) return ersa::make_error(where(file, kv.second) + "version: only 1 is read");
      } else if (key == "label") {
        r.label = kv.second.as<std::string>();
      } else if (key == "levels") {
        if (!kv.second.IsSequence()) return ersa::make_error(where(file, kv.second) + "levels: expected a list");
        for (const auto& row : kv.second) {
          RubricLevel l;
          bool have_level = false, have_program = false;
          for (const auto& f : row) {
            const std::string k = f.first.as<std::string>();
            if (k == "level") {
              l.level = f.second.as<int>(), have_level = true;
              if (l.level < 0 || l.level > 5) return ersa::make_error(where(file, f.second) + "level: must be 0-5");
            } else if (k == "program") {
              const std::string p = f.second.as<std::string>();
              have_program = true;
              if (p == "correct") l.program = ProgramQuality::Correct;
              else if (p == "partial") l.program = ProgramQuality::Partial;
              else if (p == "none") l.program = ProgramQuality::None;
              else return ersa::make_error(where(file, f.second) + "program: expected correct, partial or none");
            } else if (k == "max_hints") {
              l.max_hints = f.second.as<int>();
            } else {
              return ersa::make_error(where(file, f.first) + "unknown key '" + k + "'");
            }
          }
          if (!have_level || !have_program) return ersa::make_error(where(file, row) + "a level needs 'level' and 'program'");
          r.levels.push_back(l);
        }
      } else {
        return ersa::make_error(where(file, kv.first) + "unknown key '" + key + "'");
      }
    }
    if (r.levels.empty()) return ersa::make_error(file + ": levels: at least one level is needed");
    return r;
  } catch (const YAML::Exception& e) {
    return ersa::make_error(file + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
}

ersa::Expected<Rubric> load_rubric_file(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return ersa::make_error(path + ": cannot read the file");
  std::string text;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) text.append(buf, n);
  std::fclose(f);
  return load_rubric_string(text, path);
}

}  // namespace study
