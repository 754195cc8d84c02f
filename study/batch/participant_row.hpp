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
#include "ersa/fields.hpp"

namespace ersa::batch {

struct ParticipantRow {
  int participant = 0;             // 1-based
  std::string profile;
  std::string condition;           // between-groups designs: the group's name ("" without conditions)
  std::map<std::string, std::string> settings;  // the group's settings (KEY -> VALUE, as passed to --set)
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
  std::map<std::string, int> hints_by_kind;  // teach.json "hints_by_kind"
  std::optional<int> repairs;      // teach.json "repairs"
  std::string outcome;             // teach.json "outcome": completed | gave_up | time_limit
  std::string session;             // --replay: the session log's file name

  template <class V>
  void describe(V& v) {
    v("participant", participant, {.min = 1, .required = true, .doc = "participant number, 1-based"});
    v("profile", profile, {.doc = "profile name (replay: 'replay')"});
    v("condition", condition, {.doc = "between-groups designs: the group's name ('' without conditions)"});
    v("settings", settings, {.doc = "the group's settings, KEY -> VALUE as passed to --set"});
    v("seed", seed, {.doc = "teach seed"});
    v("test_seed", test_seed, {.doc = "seed of the test run"});
    v("status", status, {.doc = "ok | failed"});
    v("reason", reason, {.doc = "why it failed"});
    v("failed_stage", failed_stage, {.doc = "teach | program | run | score"});
    v("pacu_level", pacu_level, {.min = 0, .max = 5, .doc = "PAC-U-style level (the project's own rubric)"});
    v("program_quality", program_quality, {.doc = "correct | partial | none"});
    v("hints", hints, {.min = 0, .doc = "hints asked for"});
    v("undos", undos, {.min = 0, .doc = "UNDO presses"});
    v("teach_time_s", teach_time_s, {.unit = "s", .min = 0, .doc = "simulated teaching time"});
    v("objects_total", objects_total, {.min = 0, .doc = "objects of the test schedule"});
    v("objects_correct", objects_correct, {.min = 0, .doc = "objects handled correctly"});
    v("end_reason", end_reason, {.doc = "how the test run ended"});
    v("errors", errors, {.min = 0, .doc = "teaching errors by type (forgot_save, wrong_link, forgot_branch, botched_gesture)"});
    v("hints_by_kind", hints_by_kind, {.min = 0, .doc = "hints by the kind of the researcher's diagnosis (teach.json)"});
    v("repairs", repairs, {.min = 0, .doc = "repairs after failed test runs or undo-back hints (teach.json)"});
    v("outcome", outcome, {.doc = "how the session ended: completed | gave_up | time_limit (teach.json; empty: unknown)"});
    v("session", session, {.doc = "--replay: the session log's file name"});
  }
};

// participant.json, through the declarations above (row_from_json throws on a malformed row).
nlohmann::json to_json(const ParticipantRow& r);
ParticipantRow row_from_json(const nlohmann::json& j);

// participants.csv for rows sorted by participant: the fixed columns, then one errors_<type>
// column per error type that occurs in any row (sorted), empty cells for missing values.
std::string participants_csv(const std::vector<ParticipantRow>& rows);

// Shortest text that reads back as the same double (std::to_chars).
std::string format_double(double v);

}  // namespace ersa::batch
