// The JSON Schema of a server -> page message struct (page_messages.hpp, and the lab's messages in
// lab/lab_messages.hpp): its "type" const, every declared field required but an optional (absent
// when empty, never null), no other field; nested structs and lists likewise.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ersa/fields_json.hpp"
#include "train/page_messages.hpp"

namespace ersa::train::page {

using ojson = nlohmann::ordered_json;

inline void describe_into(ojson& s, const Meta& meta) {
  if (*meta.doc) s["description"] = std::string(meta.doc) + (*meta.unit ? std::string(" [") + meta.unit + "]" : "");
}

// The schema visitor of the messages: fields::JsonSchemaWriter for numbers, strings, enums and
// free-form JSON; here the structs (every field required but an optional, which is absent when
// empty, never null), the lists, and the drawable's array layout.
struct SchemaWriter {
  ojson props = ojson::object();
  std::vector<std::string> required;

  template <class T>
  void operator()(const char* name, T&, const Meta& meta = {}) {
    props[name] = schema_of<T>(meta);
    if constexpr (!fields::is_std_optional<T>::value) required.push_back(name);
  }
  template <class F>
  void hook(F&&) {}

  template <class T>
  static ojson schema_of(const Meta& meta) {
    if constexpr (std::is_same_v<T, Drawable>) {
      ojson s;
      describe_into(s, meta);
      s["type"] = "array";
      ojson mesh_index;
      mesh_index["type"] = "integer";
      mesh_index["minimum"] = 0;
      s["prefixItems"] = ojson::array();
      s["prefixItems"].push_back(mesh_index);
      s["items"]["type"] = "number";
      s["minItems"] = 15;
      s["maxItems"] = 15;
      return s;
    } else if constexpr (fields::is_std_optional<T>::value) {
      return schema_of<typename T::value_type>(meta);
    } else if constexpr (fields::Described<T>) {
      ojson s;
      describe_into(s, meta);
      SchemaWriter w;
      T probe{};
      probe.describe(w);
      s["type"] = "object";
      s["properties"] = w.props;
      if (!w.required.empty()) s["required"] = w.required;
      s["additionalProperties"] = false;
      return s;
    } else if constexpr (fields::is_std_vector<T>::value || fields::is_std_array<T>::value) {
      ojson s;
      describe_into(s, meta);
      s["type"] = "array";
      Meta inner = meta;
      inner.doc = "";
      s["items"] = schema_of<typename T::value_type>(inner);
      if constexpr (fields::is_std_array<T>::value) {
        s["minItems"] = std::tuple_size_v<T>;
        s["maxItems"] = std::tuple_size_v<T>;
      }
      return s;
    } else {
      return fields::JsonSchemaWriter::schema_of<T>(meta);
    }
  }
};

template <class M>
ojson message_schema() {
  SchemaWriter w;
  M probe{};
  probe.describe(w);
  ojson props = ojson::object();
  props["type"]["const"] = M::kType;
  for (auto it = w.props.begin(); it != w.props.end(); ++it) props[it.key()] = *it;
  std::vector<std::string> required{"type"};
  required.insert(required.end(), w.required.begin(), w.required.end());
  ojson s;
  s["description"] = M::kDoc;
  s["type"] = "object";
  s["properties"] = props;
  s["required"] = required;
  s["additionalProperties"] = false;
  return s;
}


}  // namespace ersa::train::page
