// The messages `ersa lab` sends to its pages besides the training page's (train/page_messages.hpp):
// the protocol's state to the participant's page (web/lab.js) and the researcher's console
// (web/console.js), hint requests and the console's counts. Declared once like the page's:
// to_text() writes them and lab_messages_schema() is their JSON Schema
// (docs/schemas/lab-messages.schema.json, `ersa config --schema lab-messages`).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "train/page_messages.hpp"

namespace ersa::lab::msg {

struct PhaseView {
  int index = 0, count = 0;
  std::string kind, id, title, text;
  double time_limit_s = 0, elapsed_s = 0;
  template <class V>
  void describe(V& v) {
    v("index", index, {.min = 0, .doc = "the phase's index in the protocol"});
    v("count", count, {.min = 1, .doc = "number of phases"});
    v("kind", kind, {.doc = "consent | introduction | tutorial | practice | task | questionnaire | thanks"});
    v("id", id, {.doc = "the phase's id (questionnaire:ID for a questionnaire)"});
    v("title", title, {.doc = "its heading"});
    v("text", text, {.doc = "its text"});
    v("time_limit_s", time_limit_s, {.unit = "s", .min = 0, .doc = "practice and task: the time limit (0: none)"});
    v("elapsed_s", elapsed_s, {.unit = "s", .min = 0, .doc = "practice and task: time spent in it so far"});
  }
};

struct Lab {
  static constexpr const char* kType = "lab";
  static constexpr const char* kDoc = "the protocol's state: on connecting and at every change of phase (to every lab page)";
  std::string role, title, agree, decline, outcome;
  int participant = 0;
  PhaseView phase;
  std::vector<std::string> phases;
  nlohmann::json questionnaire = nlohmann::json::object();
  nlohmann::json answers = nlohmann::json::object();
  bool finished = false;
  template <class V>
  void describe(V& v) {
    v("role", role, {.doc = "participant | researcher: this page's"});
    v("participant", participant, {.min = 1, .doc = "the participant's number"});
    v("title", title, {.doc = "the study's title"});
    v("phase", phase, {.doc = "the current phase"});
    v("phases", phases, {.doc = "every phase's id, in order"});
    v("agree", agree, {.doc = "the consent page's agree button"});
    v("decline", decline, {.doc = "the consent page's decline button"});
    v("questionnaire", questionnaire,
      {.doc = "a questionnaire phase: {id, title, instructions, scale {min, max, step, low, high}, items [{id, text, low, high}]}; else {}"});
    v("answers", answers, {.doc = "a questionnaire phase: the answers given so far, item -> value (null: left out)"});
    v("finished", finished, {.doc = "the session is over (thank-you page)"});
    v("outcome", outcome, {.doc = "how the task ended: completed | time_limit | ended_by_researcher | declined (empty: not yet)"});
  }
};

struct Saved {
  static constexpr const char* kType = "saved";
  static constexpr const char* kDoc = "an answer was written to the participant's directory (to the participant's page)";
  std::string questionnaire, item;
  template <class V>
  void describe(V& v) {
    v("questionnaire", questionnaire, {.doc = "the questionnaire's id"});
    v("item", item, {.doc = "the item's id"});
  }
};

struct HintRequest {
  static constexpr const char* kType = "hint_request";
  static constexpr const char* kDoc = "the participant asked for a hint (to the researcher's console)";
  int request = 0;
  double t = 0;
  std::string suggestion_kind, suggestion;
  template <class V>
  void describe(V& v) {
    v("request", request, {.min = 1, .doc = "requests so far, this one included"});
    v("t", t, {.unit = "s", .min = 0, .doc = "the phase's time"});
    v("suggestion_kind", suggestion_kind, {.doc = "the simulated researcher's diagnosis of the program so far"});
    v("suggestion", suggestion, {.doc = "what the simulated researcher would say"});
  }
};

struct ConsoleNote {
  double t = 0;
  std::string utc, phase, text;
  template <class V>
  void describe(V& v) {
    v("t", t, {.unit = "s", .min = 0, .doc = "seconds since the session began"});
    v("utc", utc, {.doc = "wall-clock time (UTC, ISO 8601)"});
    v("phase", phase, {.doc = "the phase it was noted in"});
    v("text", text, {.doc = "the observation"});
  }
};

struct Console {
  static constexpr const char* kType = "console";
  static constexpr const char* kDoc = "the researcher's counts: after every hint, request and note (to the researcher's console)";
  int hints = 0, open_requests = 0;
  nlohmann::json hints_by_kind = nlohmann::json::object();
  std::vector<ConsoleNote> notes;
  bool participant_connected = false;
  template <class V>
  void describe(V& v) {
    v("hints", hints, {.min = 0, .doc = "hints given in the task (they count in the level)"});
    v("hints_by_kind", hints_by_kind, {.doc = "hints by kind: researcher (own words) or the diagnosis' kind"});
    v("open_requests", open_requests, {.min = 0, .doc = "hint requests not answered yet"});
    v("notes", notes, {.doc = "the observations noted so far"});
    v("participant_connected", participant_connected, {.doc = "the participant's page is connected"});
  }
};

nlohmann::ordered_json lab_messages_schema();
std::vector<std::string> lab_message_types();

}  // namespace ersa::lab::msg
