#include "config/fields_yaml.hpp"

#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace ersa::config {

std::string where(const std::string& file, const YAML::Mark& m) {
  if (m.is_null() || m.line < 0) return file;
  return file + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

YAML::Node parse_yaml(const std::string& text, const std::string& file) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(where(file, e.mark) + ": YAML syntax error: " + e.msg);
  }
}

std::string read_text_file(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open " + what + " file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void YamlReader::fail(const YAML::Mark& m, const std::string& field, const std::string& msg) const {
  std::string out = where(file_, m) + ": ";
  if (!field.empty()) out += field + ": ";
  throw ConfigError(out + msg);
}

YAML::Mark YamlReader::mark_of(std::string field) const {
  while (true) {
    if (auto it = marks_.find(field); it != marks_.end()) return it->second;
    const auto cut = field.find_last_of(".[");
    if (cut == std::string::npos) break;
    field = field.substr(0, cut);
  }
  auto it = marks_.find("");
  return it == marks_.end() ? YAML::Mark::null_mark() : it->second;
}

void YamlReader::begin_map(const YAML::Node& n, const std::string& path) {
  if (!n.IsMap()) fail(n.Mark(), path.empty() ? "(top level)" : path, "expected a map of settings");
  marks_[path] = n.Mark();
  // yaml-cpp keeps duplicated keys; the first would silently win.
  std::set<std::string> seen;
  for (auto it = n.begin(); it != n.end(); ++it) {
    if (!it->first.IsScalar()) fail(it->first.Mark(), path, "keys must be plain names");
    if (!seen.insert(it->first.Scalar()).second)
      fail(it->first.Mark(), path.empty() ? it->first.Scalar() : path + "." + it->first.Scalar(), "duplicated key");
  }
  stack_.push_back(Frame{n, path, {}});
}

void YamlReader::end_map() {
  const Frame f = stack_.back();
  stack_.pop_back();
  for (auto it = f.node.begin(); it != f.node.end(); ++it) {
    const std::string k = it->first.Scalar();
    if (f.used.count(k)) continue;
    if (f.path.empty() && ignored_.count(k)) continue;
    fail(it->first.Mark(), f.path.empty() ? k : f.path + "." + k, "unknown key");
  }
}

double YamlReader::read_double(const YAML::Node& n, const std::string& path, bool infinite_ok) {
  if (!n.IsScalar()) fail(n.Mark(), path, "expected a number");
  const std::string& s = n.Scalar();
  double v = 0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(n.Mark(), path, "expected a number, got '" + s + "'");
  }
  if (std::isnan(v) || (std::isinf(v) && !infinite_ok)) fail(n.Mark(), path, "expected a finite number, got '" + s + "'");
  return v;
}

long long YamlReader::read_integer(const YAML::Node& n, const std::string& path, long long lo, long long hi) {
  if (!n.IsScalar()) fail(n.Mark(), path, "expected an integer");
  const std::string& s = n.Scalar();
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0') fail(n.Mark(), path, "expected an integer, got '" + s + "'");
  if (errno == ERANGE || v < lo || v > hi)
    fail(n.Mark(), path, "integer " + s + " out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return v;
}

std::uint64_t YamlReader::read_unsigned(const YAML::Node& n, const std::string& path) {
  if (!n.IsScalar()) fail(n.Mark(), path, "expected a non-negative integer");
  const std::string& s = n.Scalar();
  errno = 0;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(s.c_str(), &end, 10);
  if (s.empty() || s[0] == '-' || s[0] == '+' || *end != '\0')
    fail(n.Mark(), path, "expected a non-negative integer, got '" + s + "'");
  if (errno == ERANGE) fail(n.Mark(), path, "integer " + s + " out of range");
  return v;
}

bool YamlReader::read_bool(const YAML::Node& n, const std::string& path) {
  if (!n.IsScalar()) fail(n.Mark(), path, "expected true or false");
  try {
    return n.as<bool>();
  } catch (const YAML::Exception&) {
    fail(n.Mark(), path, "expected true or false, got '" + n.Scalar() + "'");
  }
}

std::string YamlReader::read_string(const YAML::Node& n, const std::string& path) {
  if (!n.IsScalar()) fail(n.Mark(), path, "expected a string");
  return n.Scalar();
}

void YamlReader::check_range(const YAML::Node& n, const std::string& path, double v, const Meta& m) {
  if (auto p = fields::range_problem(v, m); !p.empty()) fail(n.Mark(), path, p + ", got " + fields::format_plain(v));
}

std::string emit(const YAML::Node& n) {
  YAML::Emitter e;
  e << n;
  return std::string(e.c_str()) + "\n";
}

}  // namespace ersa::config
