// Strict reading of JSON objects with the JSON path of every problem in the error message.
// Throws JsonFieldError; the public loaders turn it into an ersa::Error.
#pragma once

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <string_view>

namespace ersa::json_fields {

struct JsonFieldError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

[[noreturn]] void fail(const std::string& path, const std::string& what);

// Rejects keys other than `allowed` (list "comment" where the format allows one).
void only_keys(const nlohmann::json& j, const std::string& path, std::initializer_list<const char*> allowed);

const nlohmann::json& member(const nlohmann::json& j, const std::string& path, const char* key);
const nlohmann::json& object(const nlohmann::json& j, const std::string& path);
const nlohmann::json& array(const nlohmann::json& j, const std::string& path);
double number(const nlohmann::json& j, const std::string& path);  // finite only
int integer(const nlohmann::json& j, const std::string& path);
std::string string(const nlohmann::json& j, const std::string& path);
Eigen::Vector3d vector3(const nlohmann::json& j, const std::string& path);
// {"w","x","y","z"}; must be unit within 1e-4 (then normalised).
Eigen::Quaterniond quaternion(const nlohmann::json& j, const std::string& path);

nlohmann::ordered_json to_json(const Eigen::Vector3d& v);
nlohmann::ordered_json to_json(const Eigen::Quaterniond& q);

// Limits of every JSON reader of outside input (docs/formats/): nesting deeper than this is
// refused before parsing, so nothing recursive (copies, destruction, dumps) can overflow the stack.
inline constexpr int kMaxJsonDepth = 64;
// The first byte offset at which `text` nests arrays/objects deeper than `limit` (strings
// skipped), or npos. Linear, no allocation.
std::size_t json_depth_exceeded(std::string_view text, int limit = kMaxJsonDepth);

// "line L, column C" of a byte offset in text (for parse errors).
std::string line_column(const std::string& text, std::size_t byte_offset);

}  // namespace ersa::json_fields
