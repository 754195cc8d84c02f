#include "ersa/json_fields.hpp"

#include <cmath>
#include <cstring>

namespace ersa::json_fields {

void fail(const std::string& path, const std::string& what) {
  throw JsonFieldError("at " + (path.empty() ? std::string("/") : path) + ": " + what);
}

static std::string type_name(const nlohmann::json& j) { return j.type_name(); }

void only_keys(const nlohmann::json& j, const std::string& path, std::initializer_list<const char*> allowed) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool ok = false;
    for (const char* a : allowed) ok = ok || it.key() == a;
    if (!ok) {
      std::string list;
      for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      fail(path + "/" + it.key(), "unknown key '" + it.key() + "' (expected one of: " + list + ")");
    }
  }
}

const nlohmann::json& member(const nlohmann::json& j, const std::string& path, const char* key) {
  auto it = j.find(key);
  if (it == j.end()) fail(path, std::string("missing required key '") + key + "'");
  return *it;
}

const nlohmann::json& object(const nlohmann::json& j, const std::string& path) {
  if (!j.is_object()) fail(path, "expected an object, got " + type_name(j));
  return j;
}

const nlohmann::json& array(const nlohmann::json& j, const std::string& path) {
  if (!j.is_array()) fail(path, "expected an array, got " + type_name(j));
  return j;
}

double number(const nlohmann::json& j, const std::string& path) {
  if (!j.is_number()) fail(path, "expected a number, got " + type_name(j));
  const double v = j.get<double>();
  if (!std::isfinite(v)) fail(path, "number is not finite");
  return v;
}

int integer(const nlohmann::json& j, const std::string& path) {
  // As JSON Schema's "integer": 2 and 2.0 are the same number (the schema and the reader agree).
  if (j.is_number_float()) {
    const double d = j.get<double>();
    if (!(d == std::floor(d)) || std::abs(d) > 1e9) fail(path, "expected an integer, got " + (std::isfinite(d) ? std::to_string(d) : std::string("a non-finite number")));
    return static_cast<int>(d);
  }
  if (!j.is_number_integer()) fail(path, "expected an integer, got " + type_name(j));
  if (j.is_number_unsigned() ? j.get<std::uint64_t>() > 1000000000ULL : (j.get<std::int64_t>() < -1000000000LL || j.get<std::int64_t>() > 1000000000LL))
    fail(path, "integer " + j.dump() + " out of range (|n| <= 1e9)");
  return static_cast<int>(j.get<std::int64_t>());
}

std::string string(const nlohmann::json& j, const std::string& path) {
  if (!j.is_string()) fail(path, "expected a string, got " + type_name(j));
  return j.get<std::string>();
}

Eigen::Vector3d vector3(const nlohmann::json& j, const std::string& path) {
  array(j, path);
  if (j.size() != 3) fail(path, "expected 3 numbers, got " + std::to_string(j.size()));
  return {number(j[0], path + "/0"), number(j[1], path + "/1"), number(j[2], path + "/2")};
}

Eigen::Quaterniond quaternion(const nlohmann::json& j, const std::string& path) {
  object(j, path);
  only_keys(j, path, {"w", "x", "y", "z"});
  Eigen::Quaterniond q(number(member(j, path, "w"), path + "/w"), number(member(j, path, "x"), path + "/x"),
                       number(member(j, path, "y"), path + "/y"), number(member(j, path, "z"), path + "/z"));
  const double n = q.norm();
  if (std::abs(n - 1.0) > 1e-4) fail(path, "quaternion is not unit (norm " + std::to_string(n) + ")");
  return q.normalized();
}

nlohmann::ordered_json to_json(const Eigen::Vector3d& v) { return nlohmann::ordered_json::array({v.x(), v.y(), v.z()}); }

nlohmann::ordered_json to_json(const Eigen::Quaterniond& q) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  j["w"] = q.w();
  j["x"] = q.x();
  j["y"] = q.y();
  j["z"] = q.z();
  return j;
}

std::size_t json_depth_exceeded(std::string_view text, int limit) {
  int depth = 0;
  bool in_string = false, escaped = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (escaped) escaped = false;
      else if (c == '\\') escaped = true;
      else if (c == '"') in_string = false;
      continue;
    }
    if (c == '"') in_string = true;
    else if (c == '[' || c == '{') {
      if (++depth > limit) return i;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return std::string_view::npos;
}

std::string line_column(const std::string& text, std::size_t byte_offset) {
  std::size_t line = 1, col = 1;
  for (std::size_t i = 0; i < text.size() && i + 1 < byte_offset; ++i) {
    if (text[i] == '\n') ++line, col = 1;
    else ++col;
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(col);
}

}  // namespace ersa::json_fields
