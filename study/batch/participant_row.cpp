#include "batch/participant_row.hpp"

#include <charconv>
#include <set>

namespace ersa::batch {

std::string format_double(double v) {
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

namespace {
template <class T>
void put_opt(nlohmann::json& j, const char* k, const std::optional<T>& v) {
  j[k] = v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}
template <class T>
std::optional<T> get_opt(const nlohmann::json& j, const char* k) {
  if (!j.contains(k) || j[k].is_null()) return std::nullopt;
  return j[k].get<T>();
}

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

nlohmann::json to_json(const ParticipantRow& r) {
  nlohmann::json j;
  j["participant"] = r.participant;
  j["profile"] = r.profile;
  j["seed"] = r.seed;
  j["test_seed"] = r.test_seed;
  j["status"] = r.status;
  j["reason"] = r.reason;
  j["failed_stage"] = r.failed_stage;
  put_opt(j, "pacu_level", r.pacu_level);
  j["program_quality"] = r.program_quality;
  put_opt(j, "hints", r.hints);
  put_opt(j, "undos", r.undos);
  put_opt(j, "teach_time_s", r.teach_time_s);
  put_opt(j, "objects_total", r.objects_total);
  put_opt(j, "objects_correct", r.objects_correct);
  j["end_reason"] = r.end_reason;
  j["errors"] = r.errors;
  j["session"] = r.session;
  return j;
}

ParticipantRow row_from_json(const nlohmann::json& j) {
  ParticipantRow r;
  r.participant = j.at("participant").get<int>();
  r.profile = j.value("profile", "");
  r.seed = j.value("seed", std::uint64_t{0});
  r.test_seed = j.value("test_seed", std::uint64_t{0});
  r.status = j.value("status", "");
  r.reason = j.value("reason", "");
  r.failed_stage = j.value("failed_stage", "");
  r.pacu_level = get_opt<int>(j, "pacu_level");
  r.program_quality = j.value("program_quality", "");
  r.hints = get_opt<int>(j, "hints");
  r.undos = get_opt<int>(j, "undos");
  r.teach_time_s = get_opt<double>(j, "teach_time_s");
  r.objects_total = get_opt<int>(j, "objects_total");
  r.objects_correct = get_opt<int>(j, "objects_correct");
  r.end_reason = j.value("end_reason", "");
  if (j.contains("errors") && j["errors"].is_object())
    for (auto it = j["errors"].begin(); it != j["errors"].end(); ++it) r.errors[it.key()] = it.value().get<int>();
  r.session = j.value("session", "");
  return r;
}

std::string participants_csv(const std::vector<ParticipantRow>& rows) {
  std::set<std::string> types;
  for (const auto& r : rows)
    for (const auto& [k, v] : r.errors) types.insert(k);
  std::string out =
      "participant,profile,seed,test_seed,status,reason,pacu_level,program_quality,hints,undos,teach_time_s,"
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
    out += std::to_string(r.participant) + "," + csv_cell(r.profile) + "," + std::to_string(r.seed) + "," +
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
