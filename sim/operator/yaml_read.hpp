// Small helpers for the operator's YAML files (plan, profile): every error names
// file:line:column and the field; unknown keys are errors.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

namespace ersa::op::yaml {

struct ReadError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

inline std::string where(const std::string& file, const YAML::Node& n) {
  const auto m = n.Mark();
  if (m.line < 0) return file;
  return file + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

[[noreturn]] inline void fail(const std::string& file, const YAML::Node& n, const std::string& field, const std::string& what) {
  throw ReadError(where(file, n) + ": " + field + ": " + what);
}

inline void check_keys(const std::string& file, const YAML::Node& map, const std::string& ctx,
                       const std::vector<std::string>& allowed) {
  if (!map.IsMap()) fail(file, map, ctx, "expected a mapping");
  for (const auto& kv : map) {
    const std::string k = kv.first.as<std::string>();
    bool ok = false;
    for (const auto& a : allowed) ok = ok || a == k;
    if (!ok) fail(file, kv.first, ctx.empty() ? k : ctx + "." + k, "unknown key");
  }
}

template <class T>
T get(const std::string& file, const YAML::Node& map, const std::string& key, const std::string& ctx, T def) {
  const YAML::Node n = map[key];
  if (!n) return def;
  try {
    return n.as<T>();
  } catch (const YAML::Exception&) {
    fail(file, n, ctx.empty() ? key : ctx + "." + key, "wrong type");
  }
}

inline double get_prob(const std::string& file, const YAML::Node& map, const std::string& key, const std::string& ctx,
                       double def) {
  const double v = get<double>(file, map, key, ctx, def);
  if (!(v >= 0.0 && v <= 1.0)) fail(file, map[key], ctx + "." + key, "must be a probability in [0, 1]");
  return v;
}

inline double get_pos(const std::string& file, const YAML::Node& map, const std::string& key, const std::string& ctx,
                      double def) {
  const double v = get<double>(file, map, key, ctx, def);
  if (!(v > 0.0)) fail(file, map[key], ctx + "." + key, "must be > 0");
  return v;
}

inline Eigen::Vector3d get_vec3(const std::string& file, const YAML::Node& n, const std::string& field) {
  if (!n.IsSequence() || n.size() != 3) fail(file, n, field, "expected [x, y, z]");
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    try {
      v[i] = n[i].as<double>();
    } catch (const YAML::Exception&) {
      fail(file, n[i], field, "expected a number");
    }
  }
  return v;
}

// Loads a file; syntax errors name the line.
inline YAML::Node load(const std::string& file_name, const std::string& text) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ReadError(file_name + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                    ": YAML syntax error: " + e.msg);
  }
}

}  // namespace ersa::op::yaml
