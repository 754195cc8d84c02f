// One participant's outcome: the row of participants.csv, stored as participant.json in the
// participant's directory (the directory appears by rename only when the row is complete).
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ersa/expected.hpp"

namespace ersa::batch {

struct ParticipantRow {
  int participant = 0;             // 1-based
  std::string profile;
  std::uint64_t seed = 0;          // teach seed
  std::uint64_t test_seed = 0;     // seed of the test run
  std::string status;              // ok | failed
  std::string reason;              // failed: "teach: killed by signal 11 (SIGSEGV)", "run: timeout after 900 s"
  std::string failed_stage;        // teach | program | run | score
  std::optional<int> pacu_level;
  std::string program_quality;     // correct | partial | none
  std::optional<int> hints;
  std::optional<int> undos;
  std::optional<double> teach_time_s;
  std::optional<int> objects_total;
  std::optional<int> objects_correct;
  std::string end_reason;
  std::map<std::string, int> errors;  // teaching errors by type (teach.json "errors")
  std::string session;             // --replay: the session log's file name
};

nlohmann::json to_json(const ParticipantRow& r);
ParticipantRow row_from_json(const nlohmann::json& j);

// participants.csv for rows sorted by participant: the fixed columns, then one errors_<type>
// column per error type that occurs in any row (sorted), empty cells for missing values.
std::string participants_csv(const std::vector<ParticipantRow>& rows);

// Shortest text that reads back as the same double (std::to_chars).
std::string format_double(double v);

}  // namespace ersa::batch
