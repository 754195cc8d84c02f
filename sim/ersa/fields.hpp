// Field declarations: a config or result struct names its fields once, with unit, valid range and
// a one-line doc, in a member template `describe(V& v)`; the default is the member initialiser.
// Every reader, writer, checker and documenter (YAML and JSON archives, schema and Markdown
// generators, --set overrides) is a visitor over that one declaration (cf. Drake's Serialize with
// DRAKE_NVP). Header-only and dependency-free so the engine (sim/ersa) can use it.
//
//   struct PhysicsConfig {
//     double dt = 1e-3;
//     template <class V> void describe(V& v) {
//       v("dt", dt, {.unit = "s", .min = 0, .min_open = true, .max = 0.01, .doc = "physics step"});
//     }
//   };
//
// Supported field types: bool, int, std::uint64_t, double, std::string, enums with an
// `enum_table(E)` found by ADL, std::array<T, N>, std::vector<T>, std::optional<T> and structs with
// describe(). Ranges apply to numbers and to the numbers inside arrays and vectors.
#pragma once

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace ersa::fields {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

struct Meta {
  const char* unit = "";
  double min = -kInf;
  bool min_open = false;  // min itself is not allowed
  double max = kInf;
  bool max_open = false;
  bool required = false;  // must be given (no meaningful default)
  bool infinite_ok = false;  // .inf / -.inf are meaningful values (e.g. "no limit")
  const char* doc = "";
};

// Visitor that does nothing: used to detect describe() and by archives that skip hooks.
struct NullVisitor {
  template <class T>
  void operator()(const char*, T&, const Meta& = {}) {}
  template <class F>
  void hook(F&&) {}
};

template <class T>
concept Described = requires(T& t, NullVisitor& v) { t.describe(v); };

// A struct whose fields depend on one of its values (a fixture's kind) declares only the fields of
// that value to readers and writers, and every field to the visitors that document the format
// (they declare `static constexpr bool kEveryField = true`).
template <class V>
constexpr bool visits_every_field = requires { V::kEveryField; };

template <class E>
concept NamedEnum = std::is_enum_v<E> && requires(E e) { enum_table(e); };

template <class T>
struct is_std_array : std::false_type {};
template <class T, std::size_t N>
struct is_std_array<std::array<T, N>> : std::true_type {};
template <class T>
struct is_std_vector : std::false_type {};
template <class T, class A>
struct is_std_vector<std::vector<T, A>> : std::true_type {};
template <class T>
struct is_std_map : std::false_type {};
template <class T, class C, class A>
struct is_std_map<std::map<std::string, T, C, A>> : std::true_type {};
template <class T>
struct is_std_optional : std::false_type {};
template <class T>
struct is_std_optional<std::optional<T>> : std::true_type {};

// A list / an optional of declared structs (documented element by element).
template <class T>
struct is_vector_of_described : std::false_type {};
template <Described T, class A>
struct is_vector_of_described<std::vector<T, A>> : std::true_type {};
template <class T>
struct is_optional_described : std::false_type {};
template <Described T>
struct is_optional_described<std::optional<T>> : std::true_type {};

template <class T>
constexpr bool is_number_v = std::is_arithmetic_v<T> && !std::is_same_v<T, bool>;

// Describe a const object (writers): describe() is declared non-const once, as in Drake.
template <class T, class V>
void describe_const(const T& t, V& v) {
  const_cast<T&>(t).describe(v);
}

template <NamedEnum E>
const char* enum_name(E e) {
  for (const auto& [value, name] : enum_table(e))
    if (value == e) return name;
  return "?";
}

template <NamedEnum E>
std::optional<E> enum_from_name(std::string_view s) {
  for (const auto& [value, name] : enum_table(E{}))
    if (s == name) return value;
  return std::nullopt;
}

template <NamedEnum E>
std::string enum_choices() {
  std::string out;
  for (const auto& [value, name] : enum_table(E{})) {
    if (!out.empty()) out += ", ";
    out += "'" + std::string(name) + "'";
  }
  return out;
}

// Shortest decimal form that reads back to the same double (what every writer prints); always
// with a '.' or exponent so that it reads back as a number, not an integer.
inline std::string format_number(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, res.ptr);
  // Always a '.' in the mantissa, so that every YAML reader (PyYAML's YAML 1.1 too) reads a number.
  const auto e = s.find('e');
  if (s.find('.') == std::string::npos) s.insert(e == std::string::npos ? s.size() : e, ".0");
  return s;
}

// For messages and documents: whole numbers as integers, others in their shortest exact form.
inline std::string format_plain(double v) {
  if (std::isfinite(v) && v == std::floor(v) && std::abs(v) < 1e15) return std::to_string(static_cast<long long>(v));
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

// Empty when `v` lies in the declared range, else "must lie in [0, 1] m" and the like.
inline std::string range_problem(double v, const Meta& m) {
  const bool lo_bad = m.min_open ? !(v > m.min) : !(v >= m.min);
  const bool hi_bad = m.max_open ? !(v < m.max) : !(v <= m.max);
  if (!lo_bad && !hi_bad) return "";
  std::string unit = *m.unit ? std::string(" ") + m.unit : std::string();
  if (m.max == kInf) return std::string("must be ") + (m.min_open ? "> " : ">= ") + format_plain(m.min) + unit;
  if (m.min == -kInf) return std::string("must be ") + (m.max_open ? "< " : "<= ") + format_plain(m.max) + unit;
  return std::string("must lie in ") + (m.min_open ? "(" : "[") + format_plain(m.min) + ", " + format_plain(m.max) +
         (m.max_open ? ")" : "]") + unit;
}

// The type of a field in words, for documents and error messages.
template <class T>
std::string type_name() {
  if constexpr (std::is_same_v<T, bool>) return "bool";
  else if constexpr (std::is_same_v<T, std::string>) return "string";
  else if constexpr (std::is_floating_point_v<T>) return "number";
  else if constexpr (std::is_unsigned_v<T>) return "non-negative integer";
  else if constexpr (std::is_integral_v<T>) return "integer";
  else if constexpr (NamedEnum<T>) return "one of " + enum_choices<T>();
  else if constexpr (is_std_array<T>::value) return "list of " + std::to_string(std::tuple_size_v<T>) + " " + type_name<typename T::value_type>() + "s";
  else if constexpr (is_std_vector<T>::value) return "list of " + type_name<typename T::value_type>() + "s";
  else if constexpr (is_std_optional<T>::value) return type_name<typename T::value_type>() + " (optional)";
  else if constexpr (is_std_map<T>::value) return "map of names to " + type_name<typename T::mapped_type>() + "s";
  else if constexpr (Described<T>) return "map";
  else static_assert(sizeof(T) == 0, "unsupported field type");
}

}  // namespace ersa::fields

namespace ersa::fields {

// The first number (also inside lists) outside its declared range, as {path, problem}; for
// structs built in code, which no reader has checked.
class RangeChecker {
 public:
  std::string path, problem;

  template <class T>
  void operator()(const char* name, T& value, const Meta& meta = {}) {
    if (!problem.empty()) return;
    check(prefix_.empty() ? std::string(name) : prefix_ + "." + name, value, meta);
  }
  template <class F>
  void hook(F&&) {}

 private:
  template <class T>
  void check(const std::string& p, T& value, const Meta& meta) {
    if (!problem.empty()) return;
    if constexpr (Described<T>) {
      RangeChecker sub;
      sub.prefix_ = p;
      value.describe(sub);
      if (!sub.problem.empty()) path = sub.path, problem = sub.problem;
    } else if constexpr (is_std_optional<T>::value) {
      if (value) check(p, *value, meta);
    } else if constexpr (is_std_array<T>::value || is_std_vector<T>::value) {
      for (std::size_t i = 0; i < value.size(); ++i) check(p + "[" + std::to_string(i) + "]", value[i], meta);
    } else if constexpr (is_number_v<T>) {
      if (auto pr = range_problem(double(value), meta); !pr.empty()) path = p, problem = pr;
    }
  }
  std::string prefix_;
};

template <Described T>
std::pair<std::string, std::string> first_range_problem(const T& value) {
  RangeChecker c;
  describe_const(value, c);
  return {c.path, c.problem};
}

}  // namespace ersa::fields
