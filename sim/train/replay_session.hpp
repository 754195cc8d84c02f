// The replay of a recorded run (`ersa run --motion HZ --out DIR`, then `ersa train --replay DIR`):
// the training page shows the cell moving as it did, with a time slider, play/pause, the program
// diagram and the state the program was in at that time highlighted. Every page is a viewer; the
// recording is read once (cell/motion_record.hpp) and nothing is simulated.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cell/motion_record.hpp"
#include "ersa/program.hpp"
#include "train/protocol.hpp"
#include "train/stream_session.hpp"

namespace ersa::cell {
class WorldScene;
}
namespace world {
class World;
}

namespace ersa::train {

struct ReplayConfig {
  double dt = 0.01;             // s of the session's clock per step
  double state_rate_hz = 50.0;  // state messages per second while the picture changes
  bool diagram_svg = true;      // Graphviz for the diagram
  ProtocolConfig protocol;
};

// One transition of the run's trace (DIR/trace.jsonl).
struct ReplayStep {
  double t = 0.0;
  int step = 0;
  int transition = -1;
  int from = -1, to = -1;  // state indices of the program
};

class ReplaySession : public StreamSession {
 public:
  // Reads DIR/scenario.yaml, program.json, trace.jsonl and motion.jsonl; throws
  // std::runtime_error naming the file (and line, field) that is missing or wrong.
  explicit ReplaySession(const std::string& run_dir, ReplayConfig config = {});
  ~ReplaySession() override;

  int connect() override;
  void disconnect(int client) override;
  bool is_hand(int) const override { return false; }
  void receive(int client, std::string_view text) override;
  void step() override;
  double time() const override { return clock_; }
  double dt() const override { return cfg_.dt; }
  void publish_due(bool behind) override;
  std::vector<Outgoing> take_outbox() override;
  void set_blocking_hook(std::function<void()>) override {}
  const std::vector<std::string>& log() const override { return log_; }
  std::int64_t state_messages() const override { return state_messages_; }

  // Introspection (tests).
  double position() const { return pos_; }
  bool playing() const { return playing_; }
  double duration() const { return motion_.duration(); }
  const cell::MotionRecording& motion() const { return motion_; }
  const std::vector<ReplayStep>& steps() const { return steps_; }
  // The state the program was in at time t (the initial state before the first transition) and
  // the index into steps() of the transition taken last (-1 before the first).
  int state_at(double t, int* step_index = nullptr) const;
  std::string state_message();

 private:
  void send(int client, const nlohmann::json& j);
  void drop(int client, const std::string& why);

  ReplayConfig cfg_;
  std::string dir_;
  Program program_;
  cell::MotionRecording motion_;
  std::vector<ReplayStep> steps_;
  std::unique_ptr<world::World> world_;  // the robot model and base, and the scene's static parts
  std::unique_ptr<cell::WorldScene> scene_;
  std::string scene_msg_, program_msg_;
  std::map<int, std::int64_t> last_seq_;
  int next_client_ = 1;
  double clock_ = 0.0, pos_ = 0.0, speed_ = 1.0, last_state_clock_ = -1e9, published_pos_ = -1.0;
  bool playing_ = false, force_publish_ = true;
  std::int64_t applied_seq_ = 0, state_messages_ = 0;
  std::vector<Outgoing> outbox_;
  std::vector<std::string> log_;
};

}  // namespace ersa::train
