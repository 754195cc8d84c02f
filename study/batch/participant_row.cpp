#include "batch/participant_row.hpp"

#include <charconv>
#include <set>
#include <stdexcept>

#include "ersa/fields_json.hpp"
#include "operator/profile.hpp"

namespace ersa::batch {

std::string format_double(double v) {
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

namespace {

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}
template <class T>
std::string cell(const std::optional<T>& v) {
  if (!v) return "";
  if constexpr (std::is_floating_point_v<T>) return format_double(*v);
  else return std::to_string(*v);
}
}  // namespace

nlohmann::json to_json(const ParticipantRow& r) { return nlohmann::json::parse(fields::JsonWriter::write(r).dump()); }

ParticipantRow row_from_json(const nlohmann::json& j) {
  try {
    return fields::JsonReader::read<ParticipantRow>(j);
  } catch (const fields::JsonFieldError& e) {
    throw std::runtime_error(std::string("participant.json: ") + e.what());
  }
}

namespace {
// The error types a participant can make: the profile's error rates name them (one name per thing).
struct FieldNames {
  std::vector<std::string> names;
  template <class T>
  void operator()(const char* name, T&, const fields::Meta& = {}) {
    names.emplace_back(name);
  }
  template <class F>
  void hook(F&&) {}
};
}  // namespace

std::string participants_csv(const std::vector<ParticipantRow>& rows) {
  // Every error type is always a column, so studies concatenate; a type only some rows have is added.
  std::set<std::string> types;
  FieldNames known;
  op::ErrorRates rates;
  rates.describe(known);
  types.insert(known.names.begin(), known.names.end());
  for (const auto& r : rows)
    for (const auto& [k, v] : r.errors) types.insert(k);
  std::string out =
      "participant,profile,condition,seed,test_seed,status,reason,pacu_level,program_quality,hints,undos,teach_time_s,"
      "objects_total,objects_correct,end_reason,errors_total";
  for (const auto& t : types) out += ",errors_" + csv_cell(t);
  out += ",session\n";
  for (const auto& r : rows) {
    std::optional<int> total;
    if (r.status == "ok" || !r.errors.empty()) {
      int n = 0;
      for (const auto& [k, v] : r.errors) n += v;
      if (r.status == "ok") total = n;
    }
    out += std::to_string(r.participant) + "," + csv_cell(r.profile) + "," + csv_cell(r.condition) + "," + std::to_string(r.seed) + "," +
           std::to_string(r.test_seed) + "," + r.status + "," + csv_cell(r.reason) + "," + cell(r.pacu_level) + "," +
           r.program_quality + "," + cell(r.hints) + "," + cell(r.undos) + "," + cell(r.teach_time_s) + "," +
           cell(r.objects_total) + "," + cell(r.objects_correct) + "," + csv_cell(r.end_reason) + "," + cell(total);
    for (const auto& t : types) {
      auto it = r.errors.find(t);
      out += ",";
      if (it != r.errors.end()) out += std::to_string(it->second);
      else if (r.status == "ok") out += "0";
    }
    out += "," + csv_cell(r.session) + "\n";
  }
  return out;
}

}  // namespace ersa::batch
