// The JSON archive of the field declarations (ersa/fields.hpp): the result files (teach.json,
// result.json, participant rows, summary.json) are written and read through the same
// declarations, and their JSON Schemas (docs/schemas/) are generated from them.
#pragma once

#include <nlohmann/json.hpp>

#include <stdexcept>
#include <string>

#include "ersa/fields.hpp"

namespace ersa::fields {

struct JsonFieldError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class JsonWriter {
 public:
  template <Described T>
  static nlohmann::ordered_json write(const T& v) {
    return JsonWriter::value_of(v);
  }
  template <class T>
  void operator()(const char* name, T& v, const Meta& = {}) {
    if constexpr (is_std_optional<T>::value) {
      if (!v) return;
    }
    if constexpr (std::is_same_v<T, nlohmann::json>) {
      if (v.is_null()) return;  // free-form and absent
    }
    out_[name] = value_of(v);
  }
  template <class F>
  void hook(F&&) {}

  template <class T>
  static nlohmann::ordered_json value_of(const T& v) {
    if constexpr (Described<T>) {
      JsonWriter w;
      w.out_ = nlohmann::ordered_json::object();
      describe_const(v, w);
      return w.out_;
    } else if constexpr (is_std_optional<T>::value) {
      return v ? value_of(*v) : nlohmann::ordered_json(nullptr);
    } else if constexpr (NamedEnum<T>) {
      return enum_name(v);
    } else if constexpr (std::is_same_v<T, nlohmann::json> || std::is_same_v<T, nlohmann::ordered_json>) {
      return v;
    } else if constexpr (is_std_array<T>::value || is_std_vector<T>::value) {
      auto a = nlohmann::ordered_json::array();
      for (const auto& e : v) a.push_back(value_of(e));
      return a;
    } else if constexpr (is_std_map<T>::value) {
      auto o = nlohmann::ordered_json::object();
      for (const auto& [k, e] : v) o[k] = value_of(e);
      return o;
    } else {
      return v;
    }
  }

 private:
  nlohmann::ordered_json out_;
};

// Strict reader: unknown keys, wrong types and out-of-range values are errors naming the JSON
// path (`$.objects[2].outcome`).
class JsonReader {
 public:
  template <Described T>
  static T read(const nlohmann::json& j, T out = {}) {
    JsonReader r;
    r.read_value(j, "$", out, Meta{});
    return out;
  }

  template <class T>
  void operator()(const char* name, T& v, const Meta& meta = {}) {
    const nlohmann::json& obj = *stack_.back().first;
    const std::string path = stack_.back().second + "." + name;
    used_.back().push_back(name);
    auto it = obj.find(name);
    if (it == obj.end()) {
      if (meta.required) throw JsonFieldError(path + ": missing (required)");
      return;
    }
    read_value(*it, path, v, meta);
  }
  template <class F>
  void hook(F&& f) {
    f();
  }

  template <class T>
  void read_value(const nlohmann::json& j, const std::string& path, T& out, const Meta& meta) {
    if constexpr (is_std_optional<T>::value) {
      if (j.is_null()) {
        out.reset();
        return;
      }
      typename T::value_type v{};
      read_value(j, path, v, meta);
      out = std::move(v);
    } else if constexpr (Described<T>) {
      if (!j.is_object()) throw JsonFieldError(path + ": expected an object");
      stack_.push_back({&j, path});
      used_.emplace_back();
      out.describe(*this);
      for (auto it = j.begin(); it != j.end(); ++it) {
        bool known = false;
        for (const auto& k : used_.back()) known = known || k == it.key();
        if (!known) throw JsonFieldError(path + "." + it.key() + ": unknown key");
      }
      used_.pop_back();
      stack_.pop_back();
    } else if constexpr (std::is_same_v<T, nlohmann::json>) {
      out = j;
    } else if constexpr (std::is_same_v<T, bool>) {
      if (!j.is_boolean()) throw JsonFieldError(path + ": expected true or false");
      out = j.get<bool>();
    } else if constexpr (std::is_same_v<T, std::string>) {
      if (!j.is_string()) throw JsonFieldError(path + ": expected a string");
      out = j.get<std::string>();
    } else if constexpr (NamedEnum<T>) {
      if (!j.is_string()) throw JsonFieldError(path + ": expected one of " + enum_choices<T>());
      auto e = enum_from_name<T>(j.get<std::string>());
      if (!e) throw JsonFieldError(path + ": expected one of " + enum_choices<T>() + ", got '" + j.get<std::string>() + "'");
      out = *e;
    } else if constexpr (std::is_floating_point_v<T>) {
      if (!j.is_number()) throw JsonFieldError(path + ": expected a number");
      out = j.get<double>();
      check(path, double(out), meta);
    } else if constexpr (std::is_integral_v<T>) {
      if (!j.is_number_integer()) throw JsonFieldError(path + ": expected an integer");
      if constexpr (std::is_unsigned_v<T>) {
        if (j.is_number_unsigned()) out = j.get<T>();
        else if (j.get<long long>() < 0) throw JsonFieldError(path + ": expected a non-negative integer");
        else out = T(j.get<long long>());
      } else {
        const long long v = j.get<long long>();
        if (v < std::numeric_limits<T>::min() || v > std::numeric_limits<T>::max())
          throw JsonFieldError(path + ": integer out of range");
        out = T(v);
      }
      check(path, double(out), meta);
    } else if constexpr (is_std_map<T>::value) {
      if (!j.is_object()) throw JsonFieldError(path + ": expected an object");
      out.clear();
      for (auto it = j.begin(); it != j.end(); ++it) read_value(*it, path + "." + it.key(), out[it.key()], meta);
    } else if constexpr (is_std_vector<T>::value || is_std_array<T>::value) {
      if (!j.is_array()) throw JsonFieldError(path + ": expected a list");
      if constexpr (is_std_array<T>::value) {
        if (j.size() != out.size()) throw JsonFieldError(path + ": expected " + std::to_string(out.size()) + " values");
      } else {
        out.assign(j.size(), typename T::value_type{});
      }
      for (std::size_t i = 0; i < j.size(); ++i) read_value(j[i], path + "[" + std::to_string(i) + "]", out[i], meta);
    } else {
      static_assert(sizeof(T) == 0, "unsupported field type");
    }
  }

 private:
  void check(const std::string& path, double v, const Meta& m) {
    if (auto p = range_problem(v, m); !p.empty()) throw JsonFieldError(path + ": " + p);
  }
  std::vector<std::pair<const nlohmann::json*, std::string>> stack_;
  std::vector<std::vector<std::string>> used_;
};

// JSON Schema (draft 2020-12) of a declared struct: types, ranges, required fields, docs and units.
class JsonSchemaWriter {
 public:
  static constexpr bool kEveryField = true;
  template <Described T>
  static nlohmann::ordered_json schema(const std::string& title) {
    auto s = schema_of<T>(Meta{});
    nlohmann::ordered_json out;
    out["$schema"] = "https://json-schema.org/draft/2020-12/schema";
    out["title"] = title;
    for (auto& [k, v] : s.items()) out[k] = v;
    return out;
  }

  template <class T>
  void operator()(const char* name, T&, const Meta& meta = {}) {
    props_[name] = schema_of<T>(meta);
    if (meta.required) required_.push_back(name);
  }
  template <class F>
  void hook(F&&) {}

  template <class T>
  static nlohmann::ordered_json schema_of(const Meta& meta) {
    nlohmann::ordered_json s;
    if (*meta.doc) s["description"] = std::string(meta.doc) + (*meta.unit ? std::string(" [") + meta.unit + "]" : "");
    if constexpr (is_std_optional<T>::value) {
      auto inner = schema_of<typename T::value_type>(meta);
      // Absent or null.
      nlohmann::ordered_json any;
      if (inner.contains("description")) any["description"] = inner["description"];
      any["anyOf"] = {inner, {{"type", "null"}}};
      return any;
    } else if constexpr (Described<T>) {
      JsonSchemaWriter w;
      T probe{};
      probe.describe(w);
      s["type"] = "object";
      s["properties"] = w.props_;
      if (!w.required_.empty()) s["required"] = w.required_;
      s["additionalProperties"] = false;
    } else if constexpr (std::is_same_v<T, nlohmann::json>) {
      // free-form
    } else if constexpr (std::is_same_v<T, bool>) {
      s["type"] = "boolean";
    } else if constexpr (std::is_same_v<T, std::string>) {
      s["type"] = "string";
    } else if constexpr (NamedEnum<T>) {
      auto e = nlohmann::ordered_json::array();
      for (const auto& [v, n] : enum_table(T{})) e.push_back(n);
      s["enum"] = e;
    } else if constexpr (std::is_arithmetic_v<T>) {
      s["type"] = std::is_floating_point_v<T> ? "number" : "integer";
      if (meta.min != -kInf) s[meta.min_open ? "exclusiveMinimum" : "minimum"] = meta.min;
      else if (std::is_unsigned_v<T>) s["minimum"] = 0;
      if (meta.max != kInf) s[meta.max_open ? "exclusiveMaximum" : "maximum"] = meta.max;
    } else if constexpr (is_std_map<T>::value) {
      s["type"] = "object";
      Meta inner = meta;
      inner.doc = "";
      s["additionalProperties"] = schema_of<typename T::mapped_type>(inner);
    } else if constexpr (is_std_vector<T>::value || is_std_array<T>::value) {
      s["type"] = "array";
      Meta inner = meta;
      inner.doc = "";
      s["items"] = schema_of<typename T::value_type>(inner);
      if constexpr (is_std_array<T>::value) {
        s["minItems"] = std::tuple_size_v<T>;
        s["maxItems"] = std::tuple_size_v<T>;
      }
    } else {
      static_assert(sizeof(T) == 0, "unsupported field type");
    }
    return s;
  }

 private:
  nlohmann::ordered_json props_ = nlohmann::ordered_json::object();
  std::vector<std::string> required_;
};

}  // namespace ersa::fields
