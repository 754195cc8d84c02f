// Markdown reference of declared settings (docs/configuration.md is generated from it by
// `ersa config --doc`): one row per setting with type, default, unit, range and doc.
#pragma once

#include <string>
#include <vector>

#include "config/fields_yaml.hpp"

namespace ersa::config {

struct SettingRow {
  std::string path, type, default_value, unit, range, doc;
};

class SettingLister {
 public:
  static constexpr bool kEveryField = true;
  explicit SettingLister(std::string prefix = "") : prefix_(std::move(prefix)) {}

  template <class T>
  void operator()(const char* name, T& value, const Meta& meta = {}) {
    const std::string path = prefix_.empty() ? name : prefix_ + "." + name;
    if constexpr (fields::Described<T>) {
      SettingLister sub(path);
      value.describe(sub);
      rows_.insert(rows_.end(), sub.rows_.begin(), sub.rows_.end());
    } else if constexpr (fields::is_vector_of_described<T>::value) {
      // A list of structs: document one element (default-constructed).
      typename T::value_type element{};
      SettingLister sub(path + "[]");
      element.describe(sub);
      rows_.push_back({path, "list of maps", std::to_string(value.size()) + " entries", "", "", meta.doc});
      rows_.insert(rows_.end(), sub.rows_.begin(), sub.rows_.end());
    } else if constexpr (fields::is_optional_described<T>::value) {
      typename T::value_type element{};
      if (value) element = *value;
      SettingLister sub(path);
      element.describe(sub);
      rows_.push_back({path, "map (optional)", value ? "given" : "absent", "", "", meta.doc});
      rows_.insert(rows_.end(), sub.rows_.begin(), sub.rows_.end());
    } else {
      YamlWriter w;
      std::string def = emit(w.node_of(value));
      while (!def.empty() && def.back() == '\n') def.pop_back();
      if (def.empty()) def = "~";
      rows_.push_back({path, fields::type_name<T>(), def, meta.unit, range_text(meta), meta.doc});
    }
  }
  template <class F>
  void hook(F&&) {}

  const std::vector<SettingRow>& rows() const { return rows_; }

  static std::string range_text(const Meta& m) {
    if (m.min == -fields::kInf && m.max == fields::kInf) return "";
    std::string lo = m.min == -fields::kInf ? "-inf" : fields::format_plain(m.min);
    std::string hi = m.max == fields::kInf ? "inf" : fields::format_plain(m.max);
    return std::string(m.min_open || m.min == -fields::kInf ? "(" : "[") + lo + ", " + hi + (m.max_open || m.max == fields::kInf ? ")" : "]");
  }

 private:
  std::string prefix_;
  std::vector<SettingRow> rows_;
};

template <fields::Described T>
std::vector<SettingRow> list_settings(const T& value, const std::string& prefix = "") {
  SettingLister l(prefix);
  fields::describe_const(value, l);
  return l.rows();
}

inline std::string markdown_table(const std::vector<SettingRow>& rows) {
  auto esc = [](std::string s) {
    std::string o;
    for (char c : s) o += c == '|' ? std::string("\\|") : std::string(1, c);
    return o;
  };
  std::string out = "| setting | type | default | unit | range | meaning |\n|---|---|---|---|---|---|\n";
  for (const auto& r : rows)
    out += "| `" + r.path + "` | " + esc(r.type) + " | `" + esc(r.default_value) + "` | " + r.unit + " | " + r.range + " | " + esc(r.doc) + " |\n";
  return out;
}

}  // namespace ersa::config
