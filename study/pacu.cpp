#include "study/pacu.hpp"

#include "config/fields_yaml.hpp"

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

ersa::Expected<Rubric> load_rubric_string(const std::string& text, const std::string& file) {
  try {
    ersa::config::YamlReader r(file);
    Rubric rubric;
    r.read(ersa::config::parse_yaml(text, file), rubric);
    if (rubric.levels.empty()) r.fail(r.mark_of("levels"), "levels", "at least one level is needed");
    return rubric;
  } catch (const ersa::config::ConfigError& e) {
    return ersa::make_error(e.what());
  }
}

ersa::Expected<Rubric> load_rubric_file(const std::string& path) {
  try {
    return load_rubric_string(ersa::config::read_text_file(path, "rubric"), path);
  } catch (const ersa::config::ConfigError& e) {
    return ersa::make_error(e.what());
  }
}

}  // namespace study
