// The live training session (docs/training.md): a person's mouse takes the virtual operator's
// place. The same World, guiding mode, hand (operator/hand.hpp), recognizer, programmer and
// session pipeline (operator/programming_session.hpp) as `ersa teach`; the hand's target comes
// from the page's drag messages instead of a plan. No sockets here: the server feeds text
// messages in, calls step() paced to the wall clock and sends what take_outbox() returns, so the
// logic is tested without a network.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ersa/program.hpp"
#include "ersa/programmer.hpp"
#include "operator/hand.hpp"
#include "operator/plan.hpp"
#include "operator/session_cell.hpp"
#include "operator/session_settings.hpp"
#include "train/page_messages.hpp"
#include "train/protocol.hpp"
#include "train/stream_session.hpp"
#include "train/tutorial.hpp"
#include "train/wrist_image.hpp"
#include "task/scenario.hpp"

namespace world {
class World;
class CellRobotPort;
}  // namespace world
namespace task {
class TaskRun;
}
namespace ersa::session {
class SessionWriter;
}
namespace ersa::cell {
class CellPerception;
class WorldScene;
class MotionRecorder;
}  // namespace ersa::cell

namespace ersa::op {
class ProgrammingSession;
class GuidingDriver;
}  // namespace ersa::op

namespace ersa::train {

// The mouse hand: the virtual operator's spring-damper with a lower force cap (a wild drag must
// not throw the arm around; 60 N still moves the guided arm briskly).
op::HandConfig mouse_hand_config();

struct TrainConfig {
  std::uint64_t seed = 1;             // perception noise; the session header
  std::string out_dir;                // empty: nothing is written
  std::string scenario_name;          // for the session header (the scenario file as used)
  double sample_rate_hz = 200.0;      // joint-state stream, as `ersa teach`
  double motion_rate_hz = 0.0;        // > 0: out_dir/motion.jsonl at this rate, for `ersa replay` (docs/formats/motion.md)
  op::HandConfig hand = mouse_hand_config();
  double target_tau_s = 0.01;         // low-pass of the mouse target (the page sends it in 10-16 ms jumps); 30 ms cost 13 ms of latency
  double max_reach_m = 0.12;          // the hand's target is kept this close to the grip point (with the force cap)
  double state_rate_hz = 100.0;       // pose stream to the page (>= 30 Hz; 100 Hz halves the wait for the state that shows a motion)
  double wrist_rate_hz = 2.0;         // server-rendered wrist camera image
  int wrist_width = 320, wrist_height = 240;
  double grab_radius_m = 0.25;        // a press this far from the TCP grabs nothing (not the gripper)
  bool render_wrist = true;           // off in unit tests without OSMesa
  bool diagram_svg = true;            // run Graphviz `dot` for the page's diagram
  ProtocolConfig protocol;
  op::SessionSettings settings;       // the system being programmed (the run configuration's system:)
  Eigen::Vector3d home{0.40, 0.0, 0.60};  // plan home: where the arm starts, gripper down
  double home_yaw = M_PI;                 // the participant's heading (docs/operator.md)
};


// What "Score" does (cmd_train.cpp binds it to the study's cell run on the test schedule): the
// result.json object for the program, with the hints asked so far.
using ScoreFn = std::function<nlohmann::json(const ersa::Program& program, int hints, int undos)>;

class TrainSession : public StreamSession {
 public:
  // Throws std::runtime_error when the world cannot be built or the outputs not opened.
  TrainSession(const task::Scenario& scenario, TrainConfig config, const op::Plan* plan = nullptr,
               const Tutorial* tutorial = nullptr);
  ~TrainSession();

  // Connections. The first is the hand; later ones view only (a viewer becomes the hand when
  // the hand leaves). Returns the client id.
  int connect() override;
  // A page that only ever views (the lab's researcher console): never the hand.
  int connect_viewer();
  void disconnect(int client) override;
  bool is_hand(int client) const override { return client == hand_client_; }

  // One text message from a client. Dropped messages are logged (log()) with the reason and
  // answered with a "dropped" message to that client; the session goes on.
  void receive(int client, std::string_view text) override;

  // One physics step with the hand's wrench; a joint-state sample every sample period.
  void step() override;
  double time() const override;
  double dt() const override;

  // State/wrist messages when due (by simulated time); called by the server after its steps.
  void publish_due(bool behind) override;
  std::vector<Outgoing> take_outbox() override;

  // Called after every physics step of a blocking robot motion (RUN, restore, gripper): the
  // server paces it and sends the state, so the view follows the run.
  void set_blocking_hook(std::function<void()> hook) override { blocking_hook_ = std::move(hook); }
  void set_score_fn(ScoreFn f) { score_fn_ = std::move(f); }
  void start_tutorial() { tutorial_progress_.start(); }
  // A hint given by a person (the lab's researcher console): counted by `kind` as the simulated
  // researcher's hints are (teach.json hints, hints_by_kind; the level), logged and shown.
  void researcher_hint(const std::string& kind, const std::string& answer);
  // What the simulated researcher would answer now: {diagnosis kind, answer}.
  std::pair<std::string, std::string> suggested_hint() const;
  // Score now (as the page's Score): the result.json object, also written to out_dir; null without a score function.
  nlohmann::json score();

  // Ends the stream (a motion still running is plain guiding), writes the final outputs.
  void finish();

  // Introspection (tests, bench).
  const world::World& world() const { return *cell_.world; }
  const op::ProgrammingSession& session() const { return *cell_.session; }
  const std::vector<ersa::FeedbackEvent>& feedback() const;
  const std::vector<std::string>& log() const override { return log_; }
  bool grabbed() const { return grabbed_; }
  const Eigen::Vector3d& hand_force() const { return hand_.last_force(); }
  int hints() const { return hints_; }
  std::int64_t state_messages() const override { return state_messages_; }
  std::int64_t last_applied_seq() const { return applied_seq_; }
  const TutorialProgress& tutorial() const { return tutorial_progress_; }
  std::string scene_message() const;   // meshes and drawables, sent once per connection
  std::string state_message(bool behind);
  nlohmann::json teach_json() const;

 private:
  void handle(int client, const ClientMessage& m);
  void press(ersa::CommandKind command);
  void on_sample();
  void heard(const ersa::FeedbackEvent& e);
  void program_changed();
  template <class M>
  void send(int client, const M& message);  // a page message (page_messages.hpp)
  void drop(int client, const std::string& why);
  void write_outputs();
  struct Hint {
    std::string kind, answer;  // the diagnosis kind (next_action, missing_save, ...) and what is said
  };
  Hint hint() const;
  std::optional<page::TutorialState> tutorial_state() const;
  void publish_wrist();

  task::Scenario scenario_;
  TrainConfig cfg_;
  const op::Plan* plan_;
  const Tutorial* tutorial_;
  std::optional<Tutorial> own_tutorial_;  // the tutorial rewritten for a non-default interface
  op::Hand hand_;        // before cell_: the live port's callback lets go of it
  op::SessionCell cell_;  // world, task, ports, perception, programming session
  std::unique_ptr<cell::WorldScene> scene_;
  std::unique_ptr<WristImage> wrist_;
  std::unique_ptr<session::SessionWriter> writer_;
  std::unique_ptr<cell::MotionRecorder> motion_;
  std::ofstream feedback_out_;
  std::ofstream versions_out_;  // programs.jsonl, a line per program version as it is made
  std::size_t versions_written_ = 0;

  std::map<int, std::int64_t> last_seq_;  // per client
  std::set<int> view_only_;
  int next_client_ = 1, hand_client_ = -1;
  std::vector<Outgoing> outbox_;
  std::vector<std::string> log_;
  std::function<void()> blocking_hook_;
  ScoreFn score_fn_;

  bool grabbed_ = false;
  Eigen::Vector3d grab_tcp_ = Eigen::Vector3d::Zero();
  double grab_yaw_ = 0;
  Eigen::Vector3d offset_ = Eigen::Vector3d::Zero();  // latest from the page
  double twist_ = 0;
  double tilt_ = 0;  // the page's nod (the point gesture), rad
  op::HandTarget target_, target_prev_;  // filtered
  int steps_per_sample_ = 5;
  std::int64_t step_counter_ = 0;
  double last_state_t_ = -1e9, last_wrist_t_ = -1e9;
  std::int64_t applied_seq_ = 0, state_messages_ = 0;
  double last_event_t_ = 0;
  bool in_blocking_ = false;

  int hints_ = 0, undos_ = 0, buttons_ = 0, commands_applied_ = 0, gestures_recognized_ = 0, runs_ = 0, dropped_ = 0;
  std::vector<int> applied_steps_;  // net applied commands
  std::map<std::string, int> hints_by_kind_;
  TutorialProgress tutorial_progress_;
  nlohmann::json last_result_;
};

}  // namespace ersa::train
