// The replay of a recorded run without a socket (train/replay_session.hpp): a run folder made
// here (the shipped scenario and reference program, a motion recorded from a real World, a
// trace naming the program's states), messages in as the page sends them, what the page would
// receive out. Broken folders are refused naming the file.
#include "ersa_source_dir.hpp"
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cell/motion_recorder.hpp"
#include "ersa/program_history.hpp"
#include "ersa/program_json.hpp"
#include "operator/guiding_driver.hpp"
#include "train/page_messages.hpp"
#include "train/replay_session.hpp"
#include "expect_declared.hpp"
#include "task/scenario_yaml.hpp"
#include "world/world.hpp"

namespace ersa::train {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

const std::string kRoot = ERSA_SOURCE_DIR;

// scenario.yaml, program.json, motion.jsonl (1 s at 20 Hz of a real World) and trace.jsonl
// (observe at 0.0 s, dip_above at 0.4 s, dip_at at 0.7 s, then the end line).
// over_rectangle: the arm held with the TCP 0.4 m above the object, gripper down (the wrist
// camera sees it), instead of the scenario's initial posture.
std::string make_run(const std::string& name, bool over_rectangle = false) {
  const std::string dir = std::string(ERSA_TEST_OUTPUT_DIR) + "/" + name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  auto s = task::load_scenario_file(kRoot + "/scenarios/dip_or_place.yaml");
  if (!s) throw std::runtime_error(s.error().message);
  std::ofstream(dir + "/scenario.yaml") << task::scenario_to_yaml(*s);
  fs::copy_file(kRoot + "/scenarios/programs/dip_or_place.json", dir + "/program.json");
  auto w = world::World::create(*s);
  if (!w) throw std::runtime_error(w.error().message);
  (*w)->spawn_object("dip", Eigen::Isometry3d(Eigen::Translation3d(0.5, 0.05, 0.031)));
  if (over_rectangle) {
    auto q = op::guiding_posture((*w)->robot_model(), (*w)->X_world_base(), {0.5, 0.05, 0.43}, M_PI);
    if (!q) throw std::runtime_error("no posture over the rectangle");
    (*w)->reset_arm(*q);
  }
  cell::MotionRecorder rec(dir + "/motion.jsonl", **w, 20.0);
  for (int k = 0; k < 1000; ++k) {
    rec.sample(**w);
    (*w)->step();
  }
  if (!rec.close()) throw std::runtime_error(rec.error());
  std::ofstream(dir + "/trace.jsonl") << R"({"step":0,"t":0.0,"from":"start","to":"observe","transition":0})" "\n"
                                      << R"({"step":1,"t":0.4,"from":"observe","to":"dip_above","transition":1})" "\n"
                                      << R"({"step":2,"t":0.7,"from":"dip_above","to":"dip_at","transition":3})" "\n"
                                      << R"({"end":"idle","message":"idle in state dip_at"})" "\n";
  return dir;
}

ReplayConfig config() {
  ReplayConfig c;
  c.diagram_svg = false;
  c.render_wrist = false;
  return c;
}

std::vector<json> texts(ReplaySession& r) {
  std::vector<json> out;
  for (auto& o : r.take_outbox())
    if (!o.binary) {
      out.push_back(json::parse(o.data));
      expect_declared(out.back());
    }
  return out;
}

json last_state(ReplaySession& r) {
  r.publish_due(false);
  json last;
  for (auto& m : texts(r))
    if (m["type"] == "state") last = m;
  return last;
}

std::string msg(const json& j) { return j.dump(); }

// Why the folder is refused ("(accepted)" when it is not).
std::string refusal_of(const std::string& dir) {
  try {
    ReplaySession r(dir, config());
    return "(accepted)";
  } catch (const std::runtime_error& e) {
    return e.what();
  }
}

}  // namespace

TEST(Replay, AViewerSeeksPlaysAndPausesTheRecording) {
  ReplaySession r(make_run("replay_ok"), config());
  EXPECT_NEAR(r.duration(), 0.95, 1e-9);  // 20 frames at k/20 s
  EXPECT_EQ(r.steps().size(), 3u);
  // States over time: the last transition's target, the initial state before the first.
  EXPECT_FALSE(r.is_session());
  int i = -2;
  EXPECT_EQ(r.step_at(0.39), 0);
  EXPECT_EQ(r.state_name_at(0.39, &i), "observe");
  EXPECT_EQ(i, r.steps()[0].to);
  EXPECT_EQ(r.state_name_at(0.5), "dip_above");
  EXPECT_EQ(r.state_name_at(5.0), "dip_at");
  EXPECT_EQ(r.step_at(-1.0), -1);
  EXPECT_EQ(r.state_name_at(-1.0, &i), "start");  // the reference's initial state
  EXPECT_EQ(i, 0);

  const int c = r.connect();
  EXPECT_FALSE(r.is_hand(c));
  auto hello = texts(r);
  ASSERT_GE(hello.size(), 3u);
  EXPECT_EQ(hello[0]["type"], "hello");
  EXPECT_EQ(hello[0]["role"], "viewer");
  EXPECT_EQ(hello[0]["replay"]["steps"].size(), 3u);
  EXPECT_EQ(hello[1]["type"], "scene");
  EXPECT_EQ(hello[2]["type"], "program");

  // Seek: the state message is the recorded frame and the program's state then.
  r.receive(c, msg({{"type", "seek"}, {"seq", 1}, {"t", 0.55}}));
  json s = last_state(r);
  ASSERT_FALSE(s.is_null());
  EXPECT_DOUBLE_EQ(s["replay"]["t"].get<double>(), 0.55);
  EXPECT_EQ(s["replay"]["state"], "dip_above");
  EXPECT_EQ(s["replay"]["step"], 1);
  const auto& f = r.motion().at(0.55);
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(s["q"][i].get<double>(), f.q[i], 1e-4);
  // Nothing changed: no new state message.
  EXPECT_TRUE(last_state(r).is_null());
  // Beyond the end: clamped.
  r.receive(c, msg({{"type", "seek"}, {"seq", 2}, {"t", 99.0}}));
  EXPECT_NEAR(last_state(r)["replay"]["t"].get<double>(), r.duration(), 1e-4);

  // Play from the start at 2x: 0.2 s of the session's clock is 0.4 s of the recording.
  r.receive(c, msg({{"type", "seek"}, {"seq", 3}, {"t", 0.0}}));
  r.receive(c, msg({{"type", "play"}, {"seq", 4}, {"playing", true}, {"speed", 2.0}}));
  for (int i = 0; i < 20; ++i) r.step();
  EXPECT_NEAR(r.position(), 0.4, 1e-9);
  EXPECT_TRUE(last_state(r)["replay"]["playing"].get<bool>());
  for (int i = 0; i < 200; ++i) r.step();  // runs into the end and stops there
  EXPECT_FALSE(r.playing());
  EXPECT_DOUBLE_EQ(r.position(), r.duration());
  // Play at the end starts again; pause holds.
  r.receive(c, msg({{"type", "play"}, {"seq", 5}, {"playing", true}}));
  EXPECT_DOUBLE_EQ(r.position(), 0.0);
  r.step();
  r.receive(c, msg({{"type", "play"}, {"seq", 6}, {"playing", false}}));
  const double held = r.position();
  for (int i = 0; i < 10; ++i) r.step();
  EXPECT_DOUBLE_EQ(r.position(), held);

  // Guiding, buttons and bad messages are dropped with the reason; the replay goes on.
  (void)texts(r);
  r.receive(c, msg({{"type", "button"}, {"seq", 7}, {"button", "GRIPPER"}}));
  r.receive(c, msg({{"type", "seek"}, {"seq", 8}, {"t", "soon"}}));
  r.receive(c, msg({{"type", "play"}, {"seq", 9}, {"playing", true}, {"speed", 100}}));
  std::vector<std::string> reasons;
  for (auto& m : texts(r))
    if (m["type"] == "dropped") reasons.push_back(m["reason"]);
  ASSERT_EQ(reasons.size(), 3u);
  EXPECT_NE(reasons[0].find("only watched"), std::string::npos) << reasons[0];
  EXPECT_NE(reasons[1].find("'t' must be a finite number"), std::string::npos) << reasons[1];
  EXPECT_NE(reasons[2].find("'speed' outside (0, 16]"), std::string::npos) << reasons[2];
  EXPECT_FALSE(r.playing());
}

// A teaching session's folder (ersa teach/train --motion): no trace.jsonl, the programmer's state
// from feedback.jsonl, undone states named but not highlighted, every event sent for the list.
TEST(Replay, ASessionShowsTheProgrammersStateAndItsFeedback) {
  const std::string d = make_run("replay_session");
  std::filesystem::remove(d + "/trace.jsonl");
  std::ofstream(d + "/feedback.jsonl")
      << R"({"t":0.1,"kind":"gesture","code":"pin_down","message":"gesture: pin down","data":{"gesture":"pin_down"}})" "\n"
      << R"({"t":0.1,"kind":"applied","code":"absolute_move","message":"absolute move: new state observe","data":{"from":"start","to":"observe","transition":0}})" "\n"
      << R"({"t":0.3,"kind":"applied","code":"relative_move","message":"relative move: new state s9","data":{"from":"observe","to":"s9","transition":1}})" "\n"
      << R"({"t":0.5,"kind":"applied","code":"undo","message":"undo relative move to s9: back in state observe","data":{"state":"observe","was":"s9"}})" "\n"
      << R"({"t":0.6,"kind":"applied","code":"branch","message":"branch: seeing a dip object","data":{"state":"observe"}})" "\n"
      << R"({"t":0.8,"kind":"run","code":"run","message":"run: 2 steps","data":{"state":"dip_at","was":"observe"}})" "\n";
  ReplaySession r(d, config());
  EXPECT_TRUE(r.is_session());
  ASSERT_EQ(r.steps().size(), 4u);  // new state, new state, undo, run (the branch moves nothing)
  EXPECT_EQ(r.events().size(), 6u);
  int i = -2;
  EXPECT_EQ(r.state_name_at(0.05, &i), "start");
  EXPECT_EQ(r.state_name_at(0.2, &i), "observe");
  EXPECT_GE(i, 0);
  EXPECT_EQ(r.state_name_at(0.4, &i), "s9");
  EXPECT_EQ(i, -1) << "s9 was undone: not in the final program";
  EXPECT_EQ(r.state_name_at(0.55), "observe");
  EXPECT_EQ(r.state_name_at(0.9), "dip_at");
  const int c = r.connect();
  const auto hello = texts(r);
  EXPECT_EQ(hello[0]["replay"]["kind"], "session");
  EXPECT_EQ(hello[0]["replay"]["events"].size(), 6u);
  EXPECT_EQ(hello[0]["replay"]["events"][3]["message"], "undo relative move to s9: back in state observe");
  r.receive(c, msg({{"type", "seek"}, {"seq", 1}, {"t", 0.4}}));
  const json s = last_state(r);
  EXPECT_EQ(s["replay"]["state"], "s9");
  EXPECT_EQ(s["replay"]["state_index"], -1);
  // Events out of order are refused.
  std::ofstream(d + "/feedback.jsonl", std::ios::app) << R"({"t":0.2,"kind":"applied","message":"late"})" "\n";
  EXPECT_NE(refusal_of(d).find("feedback.jsonl:7: t: before the previous event's"), std::string::npos) << refusal_of(d);
}

// With programs.jsonl (what teach, train and program write) the diagram is the program as it was
// at the slider's time: a state undone later is drawn and highlighted while it existed, and the
// page gets the version's program message before the state message when the slider crosses one.
TEST(Replay, ASessionDrawsTheProgramAsItWasAtTheSlidersTime) {
  const std::string d = make_run("replay_versions");
  std::filesystem::remove(d + "/trace.jsonl");
  std::ofstream(d + "/feedback.jsonl")
      << R"({"t":0.1,"kind":"applied","code":"absolute_move","message":"absolute move: new state observe","data":{"from":"start","to":"observe","transition":0}})" "\n"
      << R"({"t":0.3,"kind":"applied","code":"relative_move","message":"relative move: new state s9","data":{"from":"observe","to":"s9","transition":1}})" "\n"
      << R"({"t":0.5,"kind":"applied","code":"undo","message":"undo relative move to s9: back in state observe","data":{"state":"observe","was":"s9"}})" "\n";
  auto final_program = load_program_file(d + "/program.json");
  ASSERT_TRUE(final_program) << final_program.error().message;
  // start alone; start -> observe; + observe -> s9; undone: start -> observe again; the final program.
  auto cut = [&](std::size_t n, bool with_s9) {
    ProgramSpec s = final_program->spec();
    s.transitions.resize(n);
    if (with_s9) {
      s.states.push_back({"s9", std::nullopt});
      Transition t = final_program->transitions()[1];
      t.from = 1, t.to = StateId(s.states.size() - 1);
      s.transitions.push_back(t);
    }
    return Program(s);
  };
  std::vector<ProgramVersion> versions;
  add_program_version(versions, 0.0, cut(0, false));
  add_program_version(versions, 0.1, cut(1, false));
  add_program_version(versions, 0.3, cut(1, true));
  add_program_version(versions, 0.5, cut(1, false));
  add_program_version(versions, 0.9, *final_program);
  ASSERT_EQ(versions.size(), 5u);
  {
    std::ofstream f(d + "/programs.jsonl");
    for (const auto& v : versions) f << program_version_line(v) << "\n";
  }
  ReplaySession r(d, config());
  ASSERT_EQ(r.versions().size(), 5u);
  int i = -2;
  EXPECT_EQ(r.state_name_at(0.4, &i), "s9");
  EXPECT_EQ(i, int(final_program->states().size())) << "s9 is drawn (the last state of the version at 0.4 s)";
  EXPECT_EQ(r.state_name_at(0.2, &i), "observe");
  EXPECT_EQ(i, 1);
  const int c = r.connect();
  const auto hello = texts(r);
  ASSERT_GE(hello.size(), 3u);
  EXPECT_EQ(hello[0]["replay"]["versions"].size(), 5u);
  EXPECT_EQ(hello[2]["type"], "program");
  EXPECT_EQ(hello[2]["version"], 0);
  EXPECT_EQ(hello[2]["transitions"], 0);
  r.receive(c, msg({{"type", "seek"}, {"seq", 1}, {"t", 0.4}}));
  r.publish_due(false);
  auto out = texts(r);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0]["type"], "program") << "the diagram of the time first";
  EXPECT_EQ(out[0]["version"], 2);
  EXPECT_EQ(out[0]["transitions"], 2);
  EXPECT_EQ(out[0]["states"], final_program->states().size() + 1);
  EXPECT_EQ(out[1]["replay"]["state"], "s9");
  EXPECT_EQ(out[1]["replay"]["state_index"], int(final_program->states().size()));
  EXPECT_EQ(out[1]["replay"]["undone_later"], true);
  EXPECT_EQ(out[1]["replay"]["version"], 2);
  // A seek within the same version sends no diagram again.
  r.receive(c, msg({{"type", "seek"}, {"seq", 2}, {"t", 0.45}}));
  r.publish_due(false);
  out = texts(r);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0]["type"], "state");
  r.receive(c, msg({{"type", "seek"}, {"seq", 3}, {"t", 0.95}}));
  r.publish_due(false);
  out = texts(r);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0]["transitions"], final_program->transitions().size());
  EXPECT_EQ(out[1]["replay"]["undone_later"], false);
  // A broken versions file is refused naming it.
  std::ofstream(d + "/programs.jsonl", std::ios::app) << R"({"t":0.2,"program":{}})" "\n";
  EXPECT_NE(refusal_of(d).find("programs.jsonl:6: t: before the previous version's"), std::string::npos) << refusal_of(d);
}

// The wrist camera's image of the recorded frame (real OSMesa renderer, the arm held over the
// object): one JPEG at a seek showing the object, at most wrist_rate_hz while playing, none while
// paused and unmoved.
TEST(Replay, TheWristImageIsDrawnAtASeekAndAtItsRateWhilePlaying) {
  const std::string d = make_run("replay_wrist", true);
  ReplayConfig cfg = config();
  cfg.render_wrist = true;
  cfg.wrist_rate_hz = 5.0;
  ReplaySession r(d, cfg);
  const int c = r.connect();
  auto binaries = [&](std::vector<cv::Mat>* images = nullptr) {
    int n = 0;
    for (auto& o : r.take_outbox())
      if (o.binary) {
        ++n;
        if (images) images->push_back(cv::imdecode(std::vector<unsigned char>(o.data.begin(), o.data.end()), cv::IMREAD_COLOR));
      }
    return n;
  };
  r.publish_due(false);
  std::vector<cv::Mat> images;
  ASSERT_EQ(binaries(&images), 1) << "a new page gets the wrist image";
  ASSERT_FALSE(images[0].empty()) << "not a JPEG";
  EXPECT_EQ(images[0].cols, 320);
  EXPECT_EQ(images[0].rows, 240);
  cv::Scalar mean, stddev;
  cv::meanStdDev(images[0], mean, stddev);
  cv::imwrite(d + "/wrist.png", images[0]);
  EXPECT_GT(stddev[0] + stddev[1] + stddev[2], 5.0) << "a picture, not a flat colour";
  // The red dip cylinder below the camera, in the middle of the image (wrist.png beside the run).
  cv::Mat red;
  cv::inRange(images[0], cv::Scalar(0, 0, 150), cv::Scalar(90, 90, 255), red);
  const int red_pixels = cv::countNonZero(red);
  EXPECT_GT(red_pixels, 300) << "the dip object is not in the wrist image";
  const cv::Moments m = cv::moments(red, true);
  if (m.m00 > 0) {
    EXPECT_NEAR(m.m10 / m.m00, 160, 40);
    EXPECT_NEAR(m.m01 / m.m00, 120, 60);
  }
  for (int k = 0; k < 20; ++k) r.step(), r.publish_due(false);
  EXPECT_EQ(binaries(), 0) << "paused and unmoved: no image";
  r.receive(c, msg({{"type", "seek"}, {"seq", 1}, {"t", 0.5}}));
  r.publish_due(false);
  EXPECT_EQ(binaries(), 1) << "a seek draws at once";
  r.receive(c, msg({{"type", "seek"}, {"seq", 2}, {"t", 0.0}}));
  r.receive(c, msg({{"type", "play"}, {"seq", 3}, {"playing", true}, {"speed", 1.0}}));
  int playing = 0;
  for (int k = 0; k < 60 && r.playing(); ++k) {  // 0.6 s of the session's clock
    r.step();
    r.publish_due(false);
    playing += binaries();
  }
  EXPECT_GE(playing, 3);
  EXPECT_LE(playing, 4) << "at most 5 per second while playing";
  EXPECT_EQ(r.wrist_images(), 2 + playing);
}

TEST(Replay, BrokenRunFoldersAreRefusedNamingTheFile) {
  EXPECT_NE(refusal_of("/nonexistent-run").find("not a directory"), std::string::npos);
  std::string d = make_run("replay_no_motion");
  fs::remove(d + "/motion.jsonl");
  EXPECT_NE(refusal_of(d).find("motion.jsonl: missing; record the run with `ersa run --motion"), std::string::npos) << refusal_of(d);
  d = make_run("replay_bad_trace");
  std::ofstream(d + "/trace.jsonl", std::ios::app) << R"({"step":3,"t":0.9,"from":"dip_at","to":"nowhere"})" "\n";
  EXPECT_NE(refusal_of(d).find("trace.jsonl:5: a state that is not in the run's program.json"), std::string::npos) << refusal_of(d);
  d = make_run("replay_no_trace");
  fs::remove(d + "/trace.jsonl");
  EXPECT_NE(refusal_of(d).find("trace.jsonl (the run's transitions)"), std::string::npos) << refusal_of(d);
  d = make_run("replay_bad_motion");
  std::ofstream(d + "/motion.jsonl", std::ios::app) << R"({"t":0.0,"q":[0,0,0,0,0,0,0],"finger":0,"objects":[]})" "\n";
  EXPECT_NE(refusal_of(d).find("motion.jsonl:22: t: not after the previous frame's"), std::string::npos) << refusal_of(d);
  d = make_run("replay_bad_program");
  std::ofstream(d + "/program.json") << "{";
  EXPECT_NE(refusal_of(d).find("program.json"), std::string::npos) << refusal_of(d);
}

}  // namespace ersa::train
