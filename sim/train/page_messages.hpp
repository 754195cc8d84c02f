// The messages the server sends to the training page (docs/training.md, "Protocol"); the page's
// messages to the server are in protocol.hpp. Each message is a struct with its fields declared
// once in describe() (ersa/fields.hpp), like the configuration's: to_text() writes it (the
// message's "type" first, then the fields in declaration order) and page_messages_schema() is
// the JSON Schema of all of them (docs/schemas/page-messages.schema.json, `ersa config --schema
// page-messages`). A live session (train_session.hpp) and a replay (replay_session.hpp) build
// every text frame they send from these structs; the wrist camera's image is a binary frame
// (JPEG) outside the schema.
#pragma once

#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "ersa/fields_json.hpp"

namespace ersa::cell {
class WorldScene;
}

namespace ersa::train {

double round4(double v);
// `dot -Tsvg` of the text (written to tmp_path first); empty when Graphviz is missing or fails.
std::string dot_to_svg(const std::string& dot_text, const std::string& tmp_path);

namespace page {

using fields::Meta;

enum class PageRole { Hand, Viewer };
constexpr auto enum_table(PageRole) { return std::array{std::pair{PageRole::Hand, "hand"}, std::pair{PageRole::Viewer, "viewer"}}; }
enum class RecordingKind { Run, Session };
constexpr auto enum_table(RecordingKind) {
  return std::array{std::pair{RecordingKind::Run, "run"}, std::pair{RecordingKind::Session, "session"}};
}

// ------------------------------------------------------------------ parts of messages

struct TutorialStep {
  std::string id, title, text;
  template <class V>
  void describe(V& v) {
    v("id", id, {.doc = "the step's id in the tutorial file"});
    v("title", title, {.doc = "shown as the step's heading"});
    v("text", text, {.doc = "what the trainee is asked to do"});
  }
};

// A command the interface gives by gesture instead of its button (system.interface).
struct GestureInput {
  std::string gesture, command, spoken, button;
  template <class V>
  void describe(V& v) {
    v("gesture", gesture, {.doc = "the recognizer's name of the gesture (point, lift_twice, tap_twice, wiggle)"});
    v("command", command, {.doc = "the command it gives"});
    v("spoken", spoken, {.doc = "how the gesture is said (\"lift twice\")"});
    v("button", button, {.doc = "the keypad button it replaces"});
  }
};

struct TutorialState {
  std::string title;
  bool active = false, finished = false;
  int step = 0, passed = 0;
  std::vector<TutorialStep> steps;
  template <class V>
  void describe(V& v) {
    v("title", title, {.doc = "the tutorial's title"});
    v("active", active, {.doc = "started and not stopped"});
    v("step", step, {.min = 0, .doc = "index of the current step"});
    v("passed", passed, {.min = 0, .doc = "steps passed so far"});
    v("finished", finished, {.doc = "every step passed or skipped"});
    v("steps", steps, {.doc = "every step, in order"});
  }
};

// A change of the recorded program's state (a transition of a run, a command of a session).
struct ReplayMark {
  double t = 0;
  std::string to;
  template <class V>
  void describe(V& v) {
    v("t", t, {.unit = "s", .doc = "time of the change in the recording (rounded to 0.1 ms)"});
    v("to", to, {.doc = "the state's name after it"});
  }
};

// One feedback event of a recorded session, for the page's list up to the slider's time.
struct ReplayEventRow {
  double t = 0;
  std::string kind, message;
  template <class V>
  void describe(V& v) {
    v("t", t, {.unit = "s", .doc = "time of the event (rounded to 0.1 ms)"});
    v("kind", kind, {.doc = "feedback kind (applied, warning, refused, run, gesture, offer)"});
    v("message", message, {.doc = "what the programmer said"});
  }
};

struct ReplayInfo {
  std::string dir;
  double duration = 0, rate_hz = 0;
  RecordingKind kind = RecordingKind::Run;
  std::vector<ReplayMark> steps;
  std::vector<double> versions;
  std::vector<ReplayEventRow> events;
  template <class V>
  void describe(V& v) {
    v("dir", dir, {.doc = "the recording folder's name"});
    v("duration", duration, {.unit = "s", .min = 0, .doc = "length of the recording (rounded to 0.1 ms)"});
    v("rate_hz", rate_hz, {.unit = "Hz", .min = 0, .doc = "motion.jsonl's frame rate"});
    v("kind", kind, {.doc = "a run (trace.jsonl) or a teaching session (feedback.jsonl)"});
    v("steps", steps, {.doc = "every change of the program's state, in time order (the slider's marks)"});
    v("versions", versions, {.unit = "s", .doc = "times of the program's versions (programs.jsonl; one, 0, without it)"});
    v("events", events, {.doc = "a session's feedback events (empty for a run)"});
  }
};

// One drawable of the scene: on the wire the array [mesh, x, y, z, qx, qy, qz, qw, sx, sy, sz, r,
// g, b, a] (page_messages_schema() and to_json() below know this layout).
struct Drawable {
  int mesh = 0;                         // index into the scene message's meshes
  std::array<double, 3> p{};            // position in the world frame, m
  std::array<double, 4> q{0, 0, 0, 1};  // orientation (x, y, z, w)
  std::array<double, 3> scale{1, 1, 1};
  std::array<double, 4> rgba{1, 1, 1, 1};
};
void to_json(nlohmann::ordered_json& j, const Drawable& d);

// Where a replay is (in a state message).
struct ReplayPosition {
  double t = 0, frame_t = 0, duration = 0, speed = 1;
  bool playing = false, undone_later = false;
  std::string state;
  int state_index = -1, step = -1, transition = -1;
  std::uint64_t version = 0;
  template <class V>
  void describe(V& v) {
    v("t", t, {.unit = "s", .doc = "the slider's time (rounded to 0.1 ms)"});
    v("frame_t", frame_t, {.unit = "s", .doc = "time of the recorded frame drawn (rounded to 0.1 ms)"});
    v("duration", duration, {.unit = "s", .min = 0, .doc = "length of the recording (rounded to 0.1 ms)"});
    v("playing", playing, {.doc = "playing, not paused"});
    v("speed", speed, {.min = 0, .min_open = true, .max = 16, .doc = "playback speed"});
    v("state", state, {.doc = "the program's state at t"});
    v("state_index", state_index, {.min = -1, .doc = "its index in the program drawn at t (-1: not in it)"});
    v("undone_later", undone_later, {.doc = "the state is not in the final program (a session undid it)"});
    v("version", version, {.doc = "index of the program version drawn at t"});
    v("step", step, {.min = -1, .doc = "index into hello's replay.steps of the last change at or before t (-1: none yet)"});
    v("transition", transition, {.min = -1, .doc = "that change's transition index (-1: none)"});
  }
};

struct Mesh {
  std::vector<double> p, n;
  std::vector<std::uint32_t> i;
  template <class V>
  void describe(V& v) {
    v("p", p, {.unit = "m", .doc = "vertex positions x y z, in the mesh's frame (rounded to 0.01 mm)"});
    v("n", n, {.doc = "vertex normals x y z (rounded to 0.001)"});
    v("i", i, {.doc = "vertex indices, three per triangle"});
  }
};

// A feedback event as a line of feedback.jsonl has it (ersa::to_json of a FeedbackEvent; the
// payload's fields are declared with the feedback events, docs/programming.md).
struct FeedbackEventView {
  std::string kind;
  double t = 0;
  std::string code, message;
  nlohmann::json data = nlohmann::json::object();
  template <class V>
  void describe(V& v) {
    v("kind", kind, {.doc = "applied, warning, refused, run, gesture or offer"});
    v("t", t, {.unit = "s", .doc = "the command's time in the session"});
    v("code", code, {.doc = "the command or gesture name, or a warning's or refusal's code (docs/programming.md)"});
    v("message", message, {.doc = "what the programmer says"});
    v("data", data, {.doc = "details of the event (object; docs/programming.md)"});
  }
};

// ------------------------------------------------------------------ the messages
// Each has kType (the "type" on the wire) and kDoc (the schema's description of the message).

struct Hello {
  static constexpr const char* kType = "hello";
  static constexpr const char* kDoc = "first message on a connection: who the page is and what it may do";
  int client = 0;
  PageRole role = PageRole::Viewer;
  std::string scenario;
  double dt = 0;
  std::vector<std::string> buttons;
  std::vector<GestureInput> gestures;
  std::optional<TutorialState> tutorial;
  std::optional<ReplayInfo> replay;
  template <class V>
  void describe(V& v) {
    v("client", client, {.min = 1, .doc = "the connection's client id"});
    v("role", role, {.doc = "hand: this page guides and presses; viewer: it only watches"});
    v("scenario", scenario, {.doc = "the scenario's name"});
    v("dt", dt, {.unit = "s", .min = 0, .min_open = true, .doc = "the session's step"});
    v("buttons", buttons, {.doc = "the buttons the server accepts (empty in a replay); a command the interface gives by gesture has none"});
    v("gestures", gestures, {.doc = "the keypad commands the interface gives by gesture (empty for the paper's interface)"});
    v("tutorial", tutorial, {.doc = "the tutorial's state (absent without a tutorial, and in a replay)"});
    v("replay", replay, {.doc = "the recording (a replay only)"});
  }
};

struct Role {
  static constexpr const char* kType = "role";
  static constexpr const char* kDoc = "the page's role changed (the hand's page left: this viewer has the hand now)";
  PageRole role = PageRole::Hand;
  template <class V>
  void describe(V& v) {
    v("role", role, {.doc = "the page's new role"});
  }
};

struct Released {
  static constexpr const char* kType = "released";
  static constexpr const char* kDoc = "the server ended the page's grab (the robot moves by itself)";
  std::string reason;
  template <class V>
  void describe(V& v) {
    v("reason", reason, {.doc = "why, for the page's feedback list"});
  }
};

struct Dropped {
  static constexpr const char* kType = "dropped";
  static constexpr const char* kDoc = "a message of this page was dropped; nothing changed";
  std::string reason;
  template <class V>
  void describe(V& v) {
    v("reason", reason, {.doc = "why (as in the server's log)"});
  }
};

struct Tutorial {
  static constexpr const char* kType = "tutorial";
  static constexpr const char* kDoc = "the tutorial's state changed (a step passed, skipped, started, stopped)";
  TutorialState state;
  template <class V>
  void describe(V& v) {
    v("state", state, {.doc = "the tutorial's state now"});
  }
};

struct Hint {
  static constexpr const char* kType = "hint";
  static constexpr const char* kDoc = "the researcher's answer to 'Ask for a hint' (to every page)";
  int hints = 0;
  std::string kind, answer;
  template <class V>
  void describe(V& v) {
    v("hints", hints, {.min = 1, .doc = "hints asked so far, this one included"});
    v("kind", kind, {.doc = "the diagnosis of the program so far (next_action, missing_save, ..., correct; none without a teaching plan)"});
    v("answer", answer, {.doc = "what the researcher says"});
  }
};

struct Scoring {
  static constexpr const char* kType = "scoring";
  static constexpr const char* kDoc = "Score started: the program runs on the test schedule (the session waits until the score message)";
  template <class V>
  void describe(V&) {}
};

struct Score {
  static constexpr const char* kType = "score";
  static constexpr const char* kDoc = "Score finished";
  nlohmann::json result = nlohmann::json::object();
  template <class V>
  void describe(V& v) {
    v("result", result, {.doc = "the run's result.json (docs/schemas/result.schema.json), or {error} when the run failed"});
  }
};

struct Pong {
  static constexpr const char* kType = "pong";
  static constexpr const char* kDoc = "answer to the page's ping";
  double t = 0, sim_t = 0;
  template <class V>
  void describe(V& v) {
    v("t", t, {.doc = "the ping's t, echoed (the page's clock)"});
    v("sim_t", sim_t, {.unit = "s", .doc = "the session's simulated time (a replay: the slider's time)"});
  }
};

struct Feedback {
  static constexpr const char* kType = "feedback";
  static constexpr const char* kDoc = "one feedback event of the programmer (to every page)";
  FeedbackEventView event;
  template <class V>
  void describe(V& v) {
    v("event", event, {.doc = "the event, as a line of feedback.jsonl"});
  }
};

struct ProgramDiagram {
  static constexpr const char* kType = "program";
  static constexpr const char* kDoc = "the program so far and its diagram (at every connection and every change)";
  int states = 0, transitions = 0;
  std::string current, svg;
  std::optional<std::uint64_t> version, versions;
  std::optional<double> version_t;
  template <class V>
  void describe(V& v) {
    v("states", states, {.min = 0, .doc = "number of states (0 before the first sample of a session)"});
    v("transitions", transitions, {.min = 0, .doc = "number of transitions"});
    v("current", current, {.doc = "the programmer's current state (a replay: the initial state)"});
    v("svg", svg, {.doc = "the diagram (Graphviz dot -Tsvg; empty without Graphviz)"});
    v("version", version, {.doc = "index of this program version (a replay only)"});
    v("versions", versions, {.min = 1, .doc = "number of versions (a replay only)"});
    v("version_t", version_t, {.unit = "s", .doc = "time of this version (a replay only; rounded to 0.1 ms)"});
  }
};

struct State {
  static constexpr const char* kType = "state";
  static constexpr const char* kDoc = "the cell now (live: up to 100 times a second; a replay: when the picture changes)";
  double t = 0;
  std::int64_t seq = 0;
  std::array<double, 3> tcp{}, grip{}, force{}, target{};
  std::array<double, 7> q{};
  bool grabbed = false, behind = false, running = false;
  std::vector<Drawable> d;
  std::optional<ReplayPosition> replay;
  template <class V>
  void describe(V& v) {
    v("t", t, {.unit = "s", .doc = "simulated time (a replay: the slider's time); rounded to 0.1 ms"});
    v("seq", seq, {.min = 0, .doc = "seq of the last message of the page that the state has applied"});
    v("tcp", tcp, {.unit = "m", .doc = "TCP position, world frame (rounded to 0.1 mm)"});
    v("grip", grip, {.unit = "m", .doc = "the hand's grip point on the gripper, world frame (rounded to 0.1 mm)"});
    v("q", q, {.unit = "rad", .doc = "the arm's joint angles (rounded to 1e-4)"});
    v("grabbed", grabbed, {.doc = "the hand holds the gripper"});
    v("force", force, {.unit = "N", .doc = "the hand's force on the arm, world frame (rounded to 0.1 N)"});
    v("target", target, {.unit = "m", .doc = "the hand's filtered target for the TCP, world frame (rounded to 0.1 mm)"});
    v("behind", behind, {.doc = "the simulation dropped steps within the last second (cannot keep up)"});
    v("running", running, {.doc = "the robot moves by itself (RUN, restore, GRIPPER)"});
    v("d", d, {.doc = "every drawable: [mesh, x, y, z, qx, qy, qz, qw, sx, sy, sz, r, g, b, a], the static cell first, "
                      "then the robot, then the objects; numbers rounded to 1e-4"});
    v("replay", replay, {.doc = "where the replay is (a replay only)"});
  }
};

struct Scene {
  static constexpr const char* kType = "scene";
  static constexpr const char* kDoc = "the cell's meshes, once per connection (before any state)";
  std::vector<Mesh> meshes;
  std::uint64_t static_count = 0, robot_count = 0;
  template <class V>
  void describe(V& v) {
    v("meshes", meshes, {.doc = "the meshes a state's drawables name by index"});
    v("static_count", static_count, {.doc = "number of drawables of the static cell (first in a state's d)"});
    v("robot_count", robot_count, {.doc = "number of drawables of the robot (after the static ones)"});
  }
};

// The text frame of a message: {"type": kType, fields...}.
template <class M>
std::string to_text(const M& m) {
  nlohmann::ordered_json j;
  j["type"] = M::kType;
  nlohmann::ordered_json body = fields::JsonWriter::write(m);
  for (auto it = body.begin(); it != body.end(); ++it) j[it.key()] = std::move(*it);
  return j.dump();
}

// JSON Schema (draft 2020-12) of every message above: one definition per type, a text frame must
// be one of them. Every field is required except the optional ones, and no other field is allowed.
nlohmann::ordered_json page_messages_schema();
// The message types, in the schema's order.
std::vector<std::string> page_message_types();

// The page's copy of a line of feedback.jsonl (ersa::to_json of a FeedbackEvent).
FeedbackEventView feedback_event_view(const nlohmann::json& line);
// Built from the scene: its meshes (rounded as on the wire) and its drawables now.
Scene scene_of(const cell::WorldScene& scene);
std::vector<Drawable> drawables_of(const cell::WorldScene& scene);

}  // namespace page

// The scene message of a scene, as sent once per connection.
std::string scene_message(const cell::WorldScene& scene);

}  // namespace ersa::train
