// A live training session and the replay of its log (`ersa program`) perceive the same thing
// (docs/training.md, "Live session and replay"): the programmer's camera pose is the last
// joint-state sample's, not the simulated arm's (which moves on for a few steps in the live session
// and lags the log in the replay), and a button comes at its own time between two samples. An
// object the arm never touched is then seen bit for bit the same, even when BRANCH is pressed
// while the arm still settles.
#include "ersa_source_dir.hpp"
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "ersa/program_json.hpp"
#include "ersa/session_log.hpp"
#include "operator/plan.hpp"
#include "operator/replay.hpp"
#include "operator/virtual_operator.hpp"
#include "train/train_session.hpp"
#include "task/scenario_yaml.hpp"
#include "world/world.hpp"

namespace ersa::train {
namespace {

using nlohmann::json;

// A page that sends messages and steps the session as the server does.
struct Hand {
  TrainSession& s;
  int client;
  std::int64_t seq = 0;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  explicit Hand(TrainSession& session) : s(session), client(session.connect()) {}
  void send(json j) {
    j["seq"] = ++seq;
    s.receive(client, j.dump());
  }
  void steps(int n) {
    for (int i = 0; i < n; ++i) s.step();
    s.take_outbox();
  }
  void run(double seconds) { steps(static_cast<int>(std::lround(seconds / s.dt()))); }
  void grab() {
    const Eigen::Vector3d p = s.world().X_world_tcp().translation() + Eigen::Vector3d(0, 0, 0.06);
    send({{"type", "grab"}, {"point", {p.x(), p.y(), p.z()}}});
    offset.setZero();
  }
  // The hand's offset moves linearly to `to` over `seconds`, as mouse events every 16 ms.
  void drag_to(const Eigen::Vector3d& to, double seconds) {
    const int n = std::max(1, static_cast<int>(seconds / 0.016));
    const Eigen::Vector3d from = offset;
    for (int k = 1; k <= n; ++k) {
      offset = from + (double(k) / n) * (to - from);
      send({{"type", "drag"}, {"offset", {offset.x(), offset.y(), offset.z()}}, {"twist", 0}});
      run(0.016);
    }
  }
  void press(const std::string& button) { send({{"type", "button"}, {"button", button}}); }
  // Steps on for at least `seconds`, to `past` steps after a joint-state sample (one every 5 steps:
  // 200 Hz at dt 1 ms; no blocking motion so far, so the world's step count is the session's).
  void run_to_between_samples(double seconds, int past) {
    const long k = std::lround(s.time() / s.dt()) + std::lround(seconds / s.dt());
    steps(static_cast<int>(std::lround(seconds / s.dt()) + ((past - k % 5) % 5 + 5) % 5));
  }
};

std::vector<json> events(const std::vector<FeedbackEvent>& feedback, const std::string& code) {
  std::vector<json> out;
  for (const auto& e : feedback)
    if (e.code == code) out.push_back(ersa::to_json(e));
  return out;
}

TEST(LiveSessionAndReplay, BranchAndRunPressedBetweenSamplesReplayExactly) {
  auto scenario = task::load_scenario_file(std::string(ERSA_SOURCE_DIR) + "/scenarios/dip_or_place.yaml");
  ASSERT_TRUE(scenario) << scenario.error().message;
  auto plan = op::load_plan_file(std::string(ERSA_SOURCE_DIR) + "/scenarios/dip_or_place.plan.yaml");
  ASSERT_TRUE(plan) << plan.error().message;
  const task::Scenario sc = op::teaching_scenario(*scenario, *plan);  // a cube on cross 0
  const std::string out = (std::filesystem::path(ERSA_TEST_OUTPUT_DIR) / "live_replay_out").string();
  std::filesystem::remove_all(out);
  TrainConfig config;
  config.out_dir = out;
  config.render_wrist = false;
  config.diagram_svg = false;
  std::vector<FeedbackEvent> live;
  {
    TrainSession s(sc, config, &*plan);
    Hand hand(s);
    hand.run(0.5);
    // Pin down at home: an absolute move, so RUN has a transition to take.
    hand.grab();
    hand.run(1.0);
    hand.drag_to({0, 0, -0.04}, 0.35);
    hand.drag_to({0, 0, 0}, 0.35);
    hand.run(1.2);
    // Over the cube on cross 0, and BRANCH 0.1 s after the hand stops, 3 ms after a sample: the
    // arm still settles (the replayed arm, tracking the log, is millimetres behind).
    const Eigen::Vector3d d = Eigen::Vector3d(0.30, -0.30, 0.34) - s.world().X_world_tcp().translation();
    for (int k = 1; k <= 10; ++k) hand.drag_to(hand.offset + d / 10.0, 0.3);
    hand.run(0.08);
    hand.send({{"type", "release"}});
    hand.run_to_between_samples(0.02, 3);
    hand.press("BRANCH");
    hand.run_to_between_samples(0.5, 4);
    hand.press("RUN");  // from the start: the run's first transition fires at the press
    hand.run(0.5);
    s.finish();
    live = s.feedback();
  }
  ASSERT_EQ(events(live, "branch").size(), 1u);
  ASSERT_EQ(events(live, "run").size(), 1u);
  const json branch = events(live, "branch")[0];
  ASSERT_EQ(branch["data"]["input"], "sigma1") << branch.dump();

  auto log = session::read_session_file(out + "/session.jsonl");
  ASSERT_TRUE(log) << log.error().message;
  ASSERT_EQ(log->buttons.size(), 2u);
  // The presses are between samples (the case a replay at sample times got wrong).
  for (const auto& b : log->buttons) {
    double last = 0;
    for (const auto& smp : log->samples)
      if (smp.t <= b.t) last = smp.t;
    EXPECT_GT(b.t - last, 1e-3) << b.button << " at " << b.t;
  }
  auto replayed = op::replay_session(*log, sc);
  ASSERT_TRUE(replayed) << replayed.error().message;

  // BRANCH saw the cube with the same camera pose: the detection (position, bearing, range) and
  // the new input (cone and reference yaw) bit for bit.
  const auto rb = events(replayed->feedback, "branch");
  ASSERT_EQ(rb.size(), 1u);
  EXPECT_EQ(rb[0]["data"], branch["data"]) << "live:   " << branch["data"].dump() << "\nreplay: " << rb[0]["data"].dump();
  auto live_program = ersa::load_program_file(out + "/program.json");
  ASSERT_TRUE(live_program) << live_program.error().message;
  ASSERT_EQ(replayed->program.inputs().size(), 1u);
  EXPECT_EQ(json::parse(ersa::program_to_json(replayed->program))["inputs"],
            json::parse(ersa::program_to_json(*live_program))["inputs"]);
  // RUN started at its press, not at the sample before it.
  const auto rr = events(replayed->feedback, "run");
  ASSERT_EQ(rr.size(), 1u);
  const json live_steps = events(live, "run")[0]["data"]["steps"];
  ASSERT_FALSE(live_steps.empty());
  EXPECT_DOUBLE_EQ(live_steps[0]["t"].get<double>(), log->buttons[1].t);
  EXPECT_EQ(rr[0]["data"]["steps"].size(), live_steps.size());
  EXPECT_EQ(rr[0]["data"]["steps"][0]["t"], live_steps[0]["t"]);
}

}  // namespace
}  // namespace ersa::train
