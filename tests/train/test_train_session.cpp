// The training session without a socket: messages in as the page sends them, physics stepped as
// the server would (as fast as possible here), what the page would receive out. The mouse hand
// moves the arm; gestures made through drag messages are recognized by the same recognizer as
// `ersa teach`; the written session.jsonl replays (`ersa program`) into the same program.
#include "ersa_source_dir.hpp"
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "ersa/program_json.hpp"
#include "ersa/session_log.hpp"
#include "operator/plan.hpp"
#include "operator/plan_places.hpp"
#include "operator/program_compare.hpp"
#include "operator/programming_session.hpp"
#include "operator/replay.hpp"
#include "train/train_session.hpp"
#include "expect_declared.hpp"
#include "task/scenario_yaml.hpp"
#include "world/world.hpp"

namespace ersa::train {
namespace {

using nlohmann::json;

task::Scenario study() {
  auto s = task::load_scenario_file(std::string(ERSA_SOURCE_DIR) + "/scenarios/dip_or_place.yaml");
  if (!s) throw std::runtime_error(s.error().message);
  return *s;
}

TrainConfig test_config(const std::string& out = "") {
  TrainConfig c;
  c.out_dir = out;
  c.render_wrist = false;
  c.diagram_svg = false;
  return c;
}

// A page: sends messages with increasing seq, steps the session like the server's loop. The
// session's outbox is shared: collect() hands each message to the pages it is for.
struct Page;
std::vector<Page*> g_pages;
struct Page {
  TrainSession& s;
  int client;
  std::int64_t seq = 0;
  std::vector<json> got;
  Page(TrainSession& session) : s(session), client(session.connect()) { g_pages.push_back(this); }
  ~Page() { std::erase(g_pages, this); }
  void send(json j) {
    j["seq"] = ++seq;
    s.receive(client, j.dump());
  }
  void run(double seconds) {
    const int n = static_cast<int>(std::lround(seconds / s.dt()));
    for (int i = 0; i < n; ++i) {
      s.step();
      s.publish_due(false);
    }
    collect();
  }
  void collect() {
    for (auto& o : s.take_outbox())
      for (Page* p : g_pages)
        if (!o.binary && (o.client < 0 || o.client == p->client)) {
          p->got.push_back(json::parse(o.data));
          expect_declared(p->got.back());
        }
  }
  // The hand's offset moves linearly to `to` over `seconds`, as mouse events every 16 ms.
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  double twist = 0;
  void drag_to(const Eigen::Vector3d& to, double to_twist, double seconds) {
    const int n = std::max(1, static_cast<int>(seconds / 0.016));
    const Eigen::Vector3d from = offset;
    const double tw0 = twist;
    for (int k = 1; k <= n; ++k) {
      const double u = double(k) / n;
      offset = from + u * (to - from);
      twist = tw0 + u * (to_twist - tw0);
      send({{"type", "drag"}, {"offset", {offset.x(), offset.y(), offset.z()}}, {"twist", twist}});
      run(0.016);
    }
  }
  void grab() {
    const Eigen::Vector3d p = s.world().X_world_tcp().translation() + Eigen::Vector3d(0, 0, 0.06);
    send({{"type", "grab"}, {"point", {p.x(), p.y(), p.z()}}});
    offset.setZero();
    twist = 0;
  }
  int count(const std::string& type, const std::string& code = "") const {
    int n = 0;
    for (const auto& j : got)
      if (j["type"] == type && (code.empty() || (j.contains("event") && j["event"]["code"] == code) ||
                                (j.contains("reason") && j["reason"].get<std::string>().find(code) != std::string::npos)))
        ++n;
    return n;
  }
  int recognized(const std::string& gesture) const {
    int n = 0;
    for (const auto& j : got)
      if (j["type"] == "feedback" && j["event"]["kind"] == "gesture" && j["event"]["code"] == gesture &&
          j["event"]["data"]["verdict"] == "gesture")
        ++n;
    return n;
  }
};

TEST(TrainSession, FirstPageIsTheHandOthersViewAndJunkIsDroppedWithAReason) {
  TrainSession s(study(), test_config());
  Page hand(s), viewer(s);
  hand.collect();
  viewer.collect();
  EXPECT_TRUE(s.is_hand(hand.client));
  EXPECT_FALSE(s.is_hand(viewer.client));
  ASSERT_GE(hand.got.size(), 2u);
  EXPECT_EQ(hand.got[0]["type"], "hello");
  EXPECT_EQ(hand.got[0]["role"], "hand");
  EXPECT_EQ(hand.got[1]["type"], "scene");
  EXPECT_GT(hand.got[1]["meshes"].size(), 4u);
  const json* vh = nullptr;
  for (const auto& j : viewer.got)
    if (j["type"] == "hello") vh = &j;
  ASSERT_TRUE(vh);
  EXPECT_EQ((*vh)["role"], "viewer");

  viewer.send({{"type", "button"}, {"button", "VARIABLE"}});
  s.receive(hand.client, "{oops");
  s.receive(hand.client, std::string(100000, 'x'));
  hand.send({{"type", "drag"}, {"offset", {0, 0, 0}}});  // no grab
  s.receive(hand.client, R"({"type":"release","seq":1})");  // seq already used
  hand.run(0.05);
  viewer.collect();
  EXPECT_EQ(viewer.count("dropped", "viewer"), 1);
  EXPECT_EQ(hand.count("dropped", "malformed"), 1);
  EXPECT_EQ(hand.count("dropped", "oversized"), 1);
  EXPECT_EQ(hand.count("dropped", "without a grab"), 1);
  EXPECT_EQ(hand.count("dropped", "out-of-order"), 1);
  EXPECT_EQ(s.log().size(), 5u);
  EXPECT_GE(hand.count("state"), 2);  // the session goes on
  // The hand leaves: the viewer becomes the hand.
  s.disconnect(hand.client);
  EXPECT_TRUE(s.is_hand(viewer.client));
}

TEST(TrainSession, DraggingMovesTheArmWithinTheForceCap) {
  TrainSession s(study(), test_config());
  Page page(s);
  page.run(0.5);
  const Eigen::Vector3d p0 = s.world().X_world_tcp().translation();
  page.grab();
  double f_max = 0;
  page.drag_to({0.0, 0.10, 0.0}, 0.0, 0.8);
  for (int i = 0; i < 50; ++i) {
    page.run(0.02);
    f_max = std::max(f_max, s.hand_force().norm());
  }
  const Eigen::Vector3d p1 = s.world().X_world_tcp().translation();
  EXPECT_NEAR(p1.y() - p0.y(), 0.10, 0.02) << "the arm follows the hand sideways";
  EXPECT_NEAR(p1.z(), p0.z(), 0.02) << "and stays at its height";
  EXPECT_LE(f_max, mouse_hand_config().max_force + 1e-9);
  // A wild drag (the whole cell away in one event) is capped: no explosion, the arm stays on the table.
  page.send({{"type", "drag"}, {"offset", {0.0, -0.9, 0.0}}, {"twist", 0}});
  for (int i = 0; i < 25; ++i) {
    page.run(0.02);
    EXPECT_LE(s.hand_force().norm(), mouse_hand_config().max_force + 1e-9);
  }
  const Eigen::Vector3d p2 = s.world().X_world_tcp().translation();
  EXPECT_TRUE(p2.allFinite());
  EXPECT_GT(p2.z(), 0.05);
  page.send({{"type", "release"}});
  page.run(1.0);
  const Eigen::Vector3d p3 = s.world().X_world_tcp().translation();
  page.run(1.0);
  EXPECT_LT((s.world().X_world_tcp().translation() - p3).norm(), 0.01) << "released, the arm rests";
}

TEST(TrainSession, GesturesThroughDragMessagesAreRecognizedAndTheSessionReplaysToTheSameProgram) {
  const std::string out = (std::filesystem::path(ERSA_TEST_OUTPUT_DIR) / "train_session_out").string();
  std::filesystem::remove_all(out);
  const task::Scenario sc = study();
  Tutorial tut;
  tut.steps.push_back({"g", "G", "t", "", "", "grab"});
  tut.steps.push_back({"p", "P", "t", "gesture", "pin_down", ""});
  {
    TrainSession s(sc, test_config(out), nullptr, &tut);
    s.start_tutorial();
    Page page(s);
    page.run(0.5);
    // Pin down: still, down 4 cm and back up, still.
    page.grab();
    page.run(1.0);
    page.drag_to({0, 0, -0.04}, 0, 0.35);
    page.drag_to({0, 0, 0.0}, 0, 0.35);
    page.run(1.2);
    page.send({{"type", "release"}});
    page.run(0.5);
    EXPECT_EQ(page.recognized("pin_down"), 1) << "log:\n" << [&] { std::string a; for (auto& l : s.log()) a += l + "\n"; return a; }();
    EXPECT_EQ(page.count("feedback", "absolute_move"), 1);
    EXPECT_TRUE(s.tutorial().finished()) << "grab, then pin down passed the two steps";
    // Twist clockwise and back (save), after moving sideways.
    page.grab();
    page.drag_to({0.06, 0.0, 0}, 0, 0.6);
    page.run(1.0);
    page.drag_to({0.06, 0.0, 0}, 0.6, 0.4);
    page.drag_to({0.06, 0.0, 0}, 0.0, 0.4);
    page.run(1.2);
    page.send({{"type", "release"}});
    page.run(0.5);
    EXPECT_EQ(page.recognized("twist_cw"), 1);
    EXPECT_EQ(page.count("feedback", "save"), 1);
    page.send({{"type", "button"}, {"button", "VARIABLE"}});
    page.run(0.5);
    EXPECT_EQ(page.count("feedback", "variable"), 1);
    page.send({{"type", "hint"}});
    page.collect();
    EXPECT_EQ(s.hints(), 1);
    s.finish();
    EXPECT_EQ(s.session().programmer().program().transitions().size(), 2u);
  }
  // Everything written, the session header says trainee, the replay rebuilds the same program.
  for (const char* f : {"session.jsonl", "program.json", "program.dot", "feedback.jsonl", "teach.json"})
    EXPECT_TRUE(std::filesystem::exists(out + "/" + f)) << f;
  auto log = session::read_session_file(out + "/session.jsonl");
  ASSERT_TRUE(log) << log.error().message;
  EXPECT_EQ(log->header.source, "trainee");
  auto live = ersa::load_program_file(out + "/program.json");
  ASSERT_TRUE(live) << live.error().message;
  auto replayed = op::replay_session(*log, sc);
  ASSERT_TRUE(replayed) << replayed.error().message;
  op::CompareTolerance tol;
  tol.position_m = 1e-6;
  tol.angle_rad = 1e-6;
  const auto c = op::compare_programs(replayed->program, *live, tol);
  EXPECT_TRUE(c.same_structure);
  EXPECT_TRUE(c.poses_within_tolerance) << c.max_position_error_m;
  std::ifstream tj(out + "/teach.json");
  const json teach = json::parse(tj);
  EXPECT_EQ(teach["hints"], 1);
  EXPECT_EQ(teach["source"], "trainee");
  EXPECT_GE(teach["gestures_recognized"].get<int>(), 2);
}

// A pin too small to count (6 mm down and back in 0.65 s, as a first-time trainee makes it) is
// answered, as a too-small twist or circle is: "almost a pin down", with the measured depth.
TEST(TrainSession, ATooSmallPinIsAnsweredAsANearMiss) {
  TrainSession s(study(), test_config());
  Page page(s);
  page.run(0.5);
  page.grab();
  page.run(1.0);
  // Down and back in a triangle, mouse events every 16 ms (the hand's filter and the arm make the
  // TCP's excursion smaller still: about 4 mm, too slow to leave the recognizer's standstill).
  for (int k = 1; k <= 40; ++k) {
    const double u = k / 40.0;
    page.offset = {0, 0, -0.006 * (u < 0.5 ? 2 * u : 2 - 2 * u)};
    page.send({{"type", "drag"}, {"offset", {0, 0, page.offset.z()}}, {"twist", 0}});
    page.run(0.01625);
  }
  page.run(1.5);
  page.send({{"type", "release"}});
  page.run(0.5);
  std::string message;
  for (const auto& j : page.got)
    if (j["type"] == "feedback" && j["event"]["kind"] == "gesture") message = j["event"]["message"];
  EXPECT_EQ(page.recognized("pin_down"), 0);
  EXPECT_NE(message.find("almost a pin down"), std::string::npos) << "heard: '" << message << "'";
  EXPECT_NE(message.find("below minimum 10.0 mm"), std::string::npos) << message;
}

// A trainee closes the gripper on nothing: the fingers pass their closed limit (the opening goes
// negative in Bullet), and the written session log must still read back (the reader refuses a
// negative opening, so the samples carry the reading clamped at 0).
TEST(TrainSession, AGripperClosedOnNothingIsWrittenReadably) {
  const std::string out = (std::filesystem::path(ERSA_TEST_OUTPUT_DIR) / "train_gripper_out").string();
  std::filesystem::remove_all(out);
  double lowest = 1.0;
  {
    TrainSession s(study(), test_config(out));
    Page page(s);
    page.run(0.5);
    page.send({{"type", "button"}, {"button", "GRIPPER"}});
    for (int k = 0; k < 100; ++k) {
      page.run(0.02);
      lowest = std::min(lowest, s.world().finger_opening());
    }
    EXPECT_LT(s.world().finger_opening(), 1e-3) << "closed";
    s.finish();
  }
  EXPECT_LT(lowest, 0.0) << "the fingers no longer pass their limit: this test has lost its situation";
  auto log = session::read_session_file(out + "/session.jsonl");
  ASSERT_TRUE(log) << log.error().message;
  EXPECT_GT(log->samples.size(), 100u);
}

TEST(TrainSession, TheResearchersHintIsTheDiagnosisOfTheProgramSoFar) {
  auto plan = op::load_plan_file(std::string(ERSA_SOURCE_DIR) + "/scenarios/dip_or_place.plan.yaml");
  ASSERT_TRUE(plan) << plan.error().message;
  TrainSession s(study(), test_config(), &*plan);
  Page page(s);
  page.run(0.2);
  // The arm starts at the plan's home.
  EXPECT_LT((s.world().X_world_tcp().translation() - op::resolve_place(plan->home_place, study())).norm(), 0.01);
  page.send({{"type", "hint"}});
  page.collect();
  std::string answer;
  for (const auto& j : page.got)
    if (j["type"] == "hint") answer = j["answer"];
  std::string kind;
  for (const auto& j : page.got)
    if (j["type"] == "hint") kind = j["kind"];
  // Nothing taught: the researcher's diagnosis says the task's first step, where, in this layout.
  EXPECT_EQ(kind, "next_action");
  EXPECT_NE(answer.find("absolute move"), std::string::npos) << answer;
  EXPECT_NE(answer.find("over the middle of the arrival rectangle, 50 cm above the table"), std::string::npos) << answer;
  EXPECT_EQ(answer.find("observe"), std::string::npos) << "no plan label: " << answer;
  EXPECT_EQ(s.hints(), 1);
  EXPECT_EQ(s.teach_json()["hints"], 1);
  EXPECT_EQ(s.teach_json()["hints_by_kind"]["next_action"], 1);
}

TEST(TrainSession, AHintAfterAMoveDiagnosesTheProgramTaughtSoFar) {
  auto plan = op::load_plan_file(std::string(ERSA_SOURCE_DIR) + "/scenarios/dip_or_place.plan.yaml");
  ASSERT_TRUE(plan) << plan.error().message;
  // With an output directory: the hint is also written to the session log.
  const std::string out = (std::filesystem::path(ERSA_TEST_OUTPUT_DIR) / "train_hint_out").string();
  std::filesystem::remove_all(out);
  TrainSession s(study(), test_config(out), &*plan);
  Page page(s);
  page.run(0.5);
  // Pin down: an absolute move in the start state, as the task's first step is.
  page.grab();
  page.run(1.0);
  page.drag_to({0, 0, -0.04}, 0, 0.35);
  page.drag_to({0, 0, 0.0}, 0, 0.35);
  page.run(1.2);
  page.send({{"type", "release"}});
  page.run(0.5);
  ASSERT_EQ(page.count("feedback", "absolute_move"), 1);
  // Twist clockwise and back (save) after moving sideways, VARIABLE and UNDO, LOOP (refused): as
  // the browser test does before it asks.
  page.grab();
  page.drag_to({0.06, 0.0, 0}, 0, 0.6);
  page.run(1.0);
  page.drag_to({0.06, 0.0, 0}, 0.6, 0.4);
  page.drag_to({0.06, 0.0, 0}, 0.0, 0.4);
  page.run(1.2);
  page.send({{"type", "release"}});
  page.run(0.5);
  page.send({{"type", "button"}, {"button", "VARIABLE"}});
  page.run(0.5);
  page.send({{"type", "button"}, {"button", "UNDO"}});
  page.run(0.5);
  page.send({{"type", "button"}, {"button", "LOOP"}});
  page.run(0.2);
  page.send({{"type", "hint"}});
  page.collect();
  std::string answer, kind;
  for (const auto& j : page.got)
    if (j["type"] == "hint") answer = j["answer"], kind = j["kind"];
  EXPECT_FALSE(kind.empty()) << answer;
  EXPECT_FALSE(answer.empty());
  EXPECT_EQ(s.hints(), 1);
  s.finish();
  auto log = session::read_session_file(out + "/session.jsonl");
  ASSERT_TRUE(log) << log.error().message;
  int hints = 0;
  for (const auto& e : log->events)
    if (e.kind == "hint") {
      ++hints;
      EXPECT_EQ(e.data.value("diagnosis", ""), kind);
    }
  EXPECT_EQ(hints, 1);
}

}  // namespace
}  // namespace ersa::train
