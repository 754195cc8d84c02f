// The YAML archive of the field declarations (ersa/fields.hpp): one reader and one writer for
// every config struct. The reader reports `file:line:col: field: problem` for unknown and
// duplicated keys, wrong types, missing required fields and values out of the declared range,
// and remembers where each field was so that later cross-field checks can point at it.
#pragma once

#include <yaml-cpp/yaml.h>

#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "ersa/fields.hpp"

namespace ersa::config {

using fields::Meta;

struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// "file:line:col" (or just "file" when the node has no mark).
std::string where(const std::string& file, const YAML::Mark& m);

// Parses YAML text; syntax errors become ConfigError with the line.
YAML::Node parse_yaml(const std::string& text, const std::string& file);
// Reads a whole file; a missing file is a ConfigError naming it and `what` ("scenario", "plan", ...).
std::string read_text_file(const std::string& path, const std::string& what);

class YamlReader {
 public:
  explicit YamlReader(std::string file) : file_(std::move(file)) {}

  // Keys accepted at the top level and left for another reader (e.g. a scenario's `system:`).
  void ignore_top_level_key(std::string key) { ignored_.insert(std::move(key)); }

  template <fields::Described T>
  void read(const YAML::Node& root, T& out) {
    if (!root || root.IsNull()) fail(YAML::Mark::null_mark(), "", "empty file");
    read_struct(root, "", out);
  }

  // One field by dotted path (`physics.dt`, `object_classes[1].mass`) from a YAML value; used by
  // --set overrides; messages name the path (the reader's file name is the override's origin).
  template <fields::Described T>
  void read_path(T& root, const std::string& path, const YAML::Node& value);

  [[noreturn]] void fail(const YAML::Mark& m, const std::string& field, const std::string& msg) const;
  // Where `field` (or its nearest parent that appeared) was in the file.
  YAML::Mark mark_of(std::string field) const;
  const std::string& file() const { return file_; }

  // Visitor interface (called by describe()).
  template <class T>
  void operator()(const char* name, T& value, const Meta& meta = {});
  template <class F>
  void hook(F&& f) {
    f();
  }

  template <class T>
  void read_value(const YAML::Node& n, const std::string& path, T& out, const Meta& meta);

 private:
  struct Frame {
    YAML::Node node;
    std::string path;
    std::set<std::string> used;
  };

  template <class T>
  void read_struct(const YAML::Node& n, const std::string& path, T& out);
  double read_double(const YAML::Node& n, const std::string& path, bool infinite_ok);
  long long read_integer(const YAML::Node& n, const std::string& path, long long lo, long long hi);
  std::uint64_t read_unsigned(const YAML::Node& n, const std::string& path);
  bool read_bool(const YAML::Node& n, const std::string& path);
  std::string read_string(const YAML::Node& n, const std::string& path);
  void check_range(const YAML::Node& n, const std::string& path, double v, const Meta& m);
  void begin_map(const YAML::Node& n, const std::string& path);
  void end_map();

  std::string file_;
  std::set<std::string> ignored_;
  std::vector<Frame> stack_;
  std::map<std::string, YAML::Mark> marks_;
};

// Writes every field (the fully resolved configuration) as a YAML node; numbers in the shortest
// form that reads back exactly, short lists of scalars in flow style.
class YamlWriter {
 public:
  template <fields::Described T>
  static YAML::Node write(const T& value) {
    YamlWriter w;
    return w.node_of(value);
  }

  template <class T>
  void operator()(const char* name, T& value, const Meta& = {}) {
    if constexpr (fields::is_std_optional<T>::value) {
      if (!value) return;
      current_[name] = node_of(*value);
    } else {
      current_[name] = node_of(value);
    }
  }
  template <class F>
  void hook(F&&) {}

  template <class T>
  YAML::Node node_of(const T& v);

 private:
  YAML::Node current_;
};

std::string emit(const YAML::Node& n);

// ---- implementation ----------------------------------------------------------------------------

template <class T>
void YamlReader::operator()(const char* name, T& value, const Meta& meta) {
  Frame& f = stack_.back();
  const std::string path = f.path.empty() ? name : f.path + "." + name;
  f.used.insert(name);
  const YAML::Node child = f.node[name];
  if (!child) {
    if (meta.required) fail(f.node.Mark(), path, "missing (required)");
    return;
  }
  marks_[path] = child.Mark();
  read_value(child, path, value, meta);
}

template <class T>
void YamlReader::read_struct(const YAML::Node& n, const std::string& path, T& out) {
  begin_map(n, path);
  out.describe(*this);
  end_map();
}

template <class T>
void YamlReader::read_value(const YAML::Node& n, const std::string& path, T& out, const Meta& meta) {
  if constexpr (fields::is_std_optional<T>::value) {
    if (n.IsNull()) {
      out.reset();
      return;
    }
    typename T::value_type v{};
    if (out) v = *out;
    read_value(n, path, v, meta);
    out = std::move(v);
  } else if constexpr (fields::Described<T>) {
    // A struct that names a shorthand field may be given as that field's scalar alone
    // (a profile `expert` for `{name: expert}`).
    // ... or, naming a sequence shorthand, as that field's list alone (a place `[x, y, z]`).
    if constexpr (requires { T::sequence_shorthand_field; }) {
      if (n.IsSequence()) {
        YAML::Node m(YAML::NodeType::Map);
        m[T::sequence_shorthand_field] = n;
        read_struct(m, path, out);
        return;
      }
    }
    if constexpr (requires { T::shorthand_field; }) {
      if (n.IsScalar()) {
        YAML::Node m(YAML::NodeType::Map);
        m[T::shorthand_field] = n;
        read_struct(m, path, out);
        return;
      }
    }
    read_struct(n, path, out);
  } else if constexpr (fields::is_std_map<T>::value) {
    if (!n.IsMap()) fail(n.Mark(), path, "expected a map");
    T m;
    std::set<std::string> seen;
    for (auto it = n.begin(); it != n.end(); ++it) {
      if (!it->first.IsScalar()) fail(it->first.Mark(), path, "keys must be plain names");
      const std::string k = it->first.Scalar();
      if (!seen.insert(k).second) fail(it->first.Mark(), path + "." + k, "duplicated key");
      marks_[path + "." + k] = it->first.Mark();
      read_value(it->second, path + "." + k, m[k], meta);
    }
    out = std::move(m);
  } else if constexpr (std::is_same_v<T, bool>) {
    out = read_bool(n, path);
  } else if constexpr (std::is_same_v<T, std::string>) {
    out = read_string(n, path);
  } else if constexpr (fields::NamedEnum<T>) {
    const std::string s = read_string(n, path);
    auto e = fields::enum_from_name<T>(s);
    if (!e) fail(n.Mark(), path, "expected " + fields::enum_choices<T>() + ", got '" + s + "'");
    out = *e;
  } else if constexpr (std::is_floating_point_v<T>) {
    out = read_double(n, path, meta.infinite_ok);
    check_range(n, path, out, meta);
  } else if constexpr (std::is_same_v<T, std::uint64_t>) {
    out = read_unsigned(n, path);
    check_range(n, path, double(out), meta);
  } else if constexpr (std::is_integral_v<T>) {
    out = T(read_integer(n, path, std::numeric_limits<T>::min(), std::numeric_limits<T>::max()));
    check_range(n, path, double(out), meta);
  } else if constexpr (fields::is_std_array<T>::value) {
    constexpr std::size_t N = std::tuple_size_v<T>;
    if (!n.IsSequence() || n.size() != N)
      fail(n.Mark(), path, "expected a list of " + std::to_string(N) + " values");
    for (std::size_t i = 0; i < N; ++i) {
      const std::string p = path + "[" + std::to_string(i) + "]";
      marks_[p] = n[i].Mark();
      read_value(n[i], p, out[i], meta);
    }
  } else if constexpr (fields::is_std_vector<T>::value) {
    if (!n.IsSequence()) fail(n.Mark(), path, "expected a list");
    T v(n.size());
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string p = path + "[" + std::to_string(i) + "]";
      marks_[p] = n[i].Mark();
      read_value(n[i], p, v[i], meta);
    }
    out = std::move(v);
  } else {
    static_assert(sizeof(T) == 0, "unsupported field type");
  }
}

namespace detail {
// Walks the declarations along a dotted path and reads a value into the field at its end.
struct PathFinder {
  YamlReader& r;
  const YAML::Node& value;
  std::string rest;  // remaining path
  std::string done;  // consumed path
  bool found = false;

  // Splits "name[2].rest" into name, index (or -1) and rest.
  static void split(const std::string& p, std::string& head, long& index, std::string& tail) {
    const auto dot = p.find('.');
    std::string first = p.substr(0, dot);
    tail = dot == std::string::npos ? "" : p.substr(dot + 1);
    index = -1;
    if (auto b = first.find('['); b != std::string::npos && first.back() == ']') {
      index = std::stol(first.substr(b + 1, first.size() - b - 2));
      first = first.substr(0, b);
    }
    head = first;
  }

  template <class U>
  void descend(U& v, const std::string& tail, const Meta& meta) {
    if constexpr (fields::Described<U>) {
      if (tail.empty()) {
        r.read_value(value, done, v, meta);
      } else {
        PathFinder sub{r, value, tail, done};
        v.describe(sub);
        if (!sub.found) r.fail(YAML::Mark::null_mark(), done + "." + tail, "no such setting");
      }
    } else if constexpr (fields::is_std_optional<U>::value) {
      if (!v) v.emplace();
      descend(*v, tail, meta);
    } else {
      if (!tail.empty()) r.fail(YAML::Mark::null_mark(), done + "." + tail, "no such setting ('" + done + "' has no fields)");
      r.read_value(value, done, v, meta);
    }
  }

  template <class U>
  void operator()(const char* name, U& v, const Meta& meta = {}) {
    if (found) return;
    std::string head, tail;
    long index;
    split(rest, head, index, tail);
    if (head != name) return;
    found = true;
    done = done.empty() ? head : done + "." + head;
    if (index >= 0) {
      if constexpr (fields::is_std_vector<U>::value || fields::is_std_array<U>::value) {
        if (index >= long(v.size()))
          r.fail(YAML::Mark::null_mark(), done, "index " + std::to_string(index) + " out of range (" + std::to_string(v.size()) + " entries)");
        done += "[" + std::to_string(index) + "]";
        descend(v[std::size_t(index)], tail, meta);
      } else {
        r.fail(YAML::Mark::null_mark(), done, "is not a list");
      }
    } else {
      descend(v, tail, meta);
    }
  }
  template <class F>
  void hook(F&&) {}
};
}  // namespace detail

template <fields::Described T>
void YamlReader::read_path(T& root, const std::string& path, const YAML::Node& value) {
  detail::PathFinder f{*this, value, path, ""};
  root.describe(f);
  if (!f.found) fail(YAML::Mark::null_mark(), path, "no such setting");
}

template <class T>
YAML::Node YamlWriter::node_of(const T& v) {
  if constexpr (fields::Described<T>) {
    YamlWriter sub;
    sub.current_ = YAML::Node(YAML::NodeType::Map);
    fields::describe_const(v, sub);
    return sub.current_;
  } else if constexpr (fields::is_std_optional<T>::value) {
    return v ? node_of(*v) : YAML::Node(YAML::NodeType::Null);
  } else if constexpr (std::is_same_v<T, bool>) {
    return YAML::Node(v ? "true" : "false");
  } else if constexpr (std::is_same_v<T, std::string>) {
    return YAML::Node(v);
  } else if constexpr (fields::NamedEnum<T>) {
    return YAML::Node(std::string(fields::enum_name(v)));
  } else if constexpr (std::is_floating_point_v<T>) {
    return YAML::Node(fields::format_number(v));
  } else if constexpr (std::is_integral_v<T>) {
    return YAML::Node(std::to_string(v));
  } else if constexpr (fields::is_std_map<T>::value) {
    YAML::Node m(YAML::NodeType::Map);
    for (const auto& [k, e] : v) m[k] = node_of(e);
    return m;
  } else if constexpr (fields::is_std_array<T>::value || fields::is_std_vector<T>::value) {
    YAML::Node seq(YAML::NodeType::Sequence);
    bool scalars = true;
    for (const auto& e : v) {
      YAML::Node c = node_of(e);
      scalars = scalars && (c.IsScalar() || (c.IsSequence() && c.size() <= 4));
      seq.push_back(c);
    }
    if (scalars) seq.SetStyle(YAML::EmitterStyle::Flow);
    return seq;
  } else {
    static_assert(sizeof(T) == 0, "unsupported field type");
  }
}

}  // namespace ersa::config
