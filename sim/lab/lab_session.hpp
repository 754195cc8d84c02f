// One participant's session of `ersa lab` (docs/lab.md): the protocol's phases around the
// training session (train/train_session.hpp). What the server drives (a StreamSession): the
// participant's page (web/lab.html, the training page with the protocol's pages over it) and the
// researcher's console (web/console.html) connect with their own keys; in the tutorial and
// practice a training session writes DIR/practice/, in the task one writes DIR/teach/ (what
// `ersa teach` writes), and is scored at its end into DIR/run/result.json. Every answer, note, hint
// and phase change is written when it happens (lab.json and questionnaires.json atomically,
// lab_events.jsonl a line at a time), and a session started again on the same DIR continues at
// the phase it was in (a practice or task cut off by a killed server starts again, its files kept
// in DIR/interrupted-N/).
#pragma once

#include <chrono>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "lab/lab_messages.hpp"
#include "lab/protocol_file.hpp"
#include "train/stream_session.hpp"

namespace ersa::train {
class TrainSession;
}

namespace ersa::lab {

struct LabConfig {
  int participant = 1;
  std::string dir;  // the participant's directory (DIR/participants/pNNNN)
  std::string participant_key, researcher_key;  // the pages' keys (/ws?key=...)
  double dt = 0.001;                            // the clock between training sessions (the scenario's physics step)
  std::size_t max_message_bytes = 4096;
  int console_state_every = 10;                 // the console gets every 10th state of the cell (10 Hz)
};

// Makes the training session of the practice (`practice`: with the tutorial) or of the task,
// writing into out_dir.
using TrainFactory = std::function<std::unique_ptr<train::TrainSession>(const std::string& out_dir, bool practice)>;

class LabSession : public train::StreamSession {
 public:
  // Throws std::runtime_error when DIR cannot be written or its lab.json is not this protocol's.
  LabSession(const LabProtocol& protocol, LabConfig config, TrainFactory factory);
  ~LabSession() override;

  int connect() override { return -1; }  // a lab page comes with its key (connect_as)
  int connect_as(std::string_view target) override;
  void disconnect(int client) override;
  bool is_hand(int client) const override;
  void receive(int client, std::string_view text) override;
  void step() override;
  double time() const override;
  double dt() const override { return cfg_.dt; }
  void publish_due(bool behind) override;
  std::vector<train::Outgoing> take_outbox() override;
  void set_blocking_hook(std::function<void()> hook) override;
  const std::vector<std::string>& log() const override { return log_; }
  std::int64_t state_messages() const override;

  // The page key in a WebSocket target ("/ws?key=..."): participant, researcher or none. Thread-safe.
  enum class Role { None, Participant, Researcher };
  Role role_of(std::string_view target) const;

  // Ctrl-C: a running training session writes its outputs (the phase is not left).
  void finish();
  bool finished() const { return phase_ + 1 >= static_cast<int>(phases_.size()); }
  const Phase& phase() const { return phases_[phase_]; }
  const nlohmann::json& record() const { return record_; }  // lab.json
  // After the task was scored and after every answer (cmd_lab: participant.json, participants.csv).
  void set_on_change(std::function<void()> f) { on_change_ = std::move(f); }
  // The scores of every questionnaire so far, column -> value (score_columns()).
  std::map<std::string, std::optional<double>> scores() const;

 private:
  struct Client {
    Role role = Role::None;
    int train_id = -1;  // in the current training session
  };
  void handle_lab(int client, const nlohmann::json& m);
  void handle_console(int client, const nlohmann::json& m);
  void request_hint(int client);
  void enter(int index);
  void leave_training(const std::string& outcome);
  void start_training(bool practice, bool tutorial);
  void drop(int client, const std::string& why);
  void send_lab(int client);
  void send_console();
  void event(const std::string& kind, nlohmann::json data);
  void save();
  void save_answers();
  void changed();
  template <class M>
  void send(int client, const M& m);
  std::string utc_now() const;
  double since_start() const;

  LabProtocol protocol_;
  LabConfig cfg_;
  TrainFactory factory_;
  std::vector<Phase> phases_;
  int phase_ = 0;
  std::unique_ptr<train::TrainSession> train_;
  bool train_practice_ = false;
  std::size_t train_log_seen_ = 0;
  std::int64_t states_seen_ = 0;
  double clock_ = 0;  // time of the training sessions before this one, and between them
  std::map<int, Client> clients_;
  std::map<int, int> lab_of_train_;  // training session's client id -> ours
  int next_client_ = 1;
  std::vector<train::Outgoing> outbox_;
  std::vector<std::string> log_;
  std::function<void()> hook_, on_change_;
  std::ofstream events_;
  nlohmann::json record_;  // lab.json
  std::map<std::string, Answers> answers_;
  int hint_requests_ = 0, open_requests_ = 0;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point phase_start_ = start_;
  std::int64_t state_messages_before_ = 0;
};

}  // namespace ersa::lab
