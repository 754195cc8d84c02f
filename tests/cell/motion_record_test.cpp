// The motion recording of a run (cell/motion_record.hpp, docs/formats/motion.md): what is written
// is what the world was (the scene drawn from a read-back frame equals the scene drawn from the
// world at that step: one implementation against the other), samples come at the stated rate,
// and every broken file is refused with the line and the field named.
#include "cell/motion_recorder.hpp"
#include "cell/world_scene.hpp"
#include "cell_test_support.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace ersa;
using namespace ersa::cell;
using namespace ersa::cell::test;

namespace {

const char* kHeader =
    R"({"type":"header","format":"ersa-motion","version":1,"rate_hz":25,"joints":["a1","a2","a3","a4","a5","a6","a7"],"classes":["dip","place"]})";
const char* kFrame = R"({"t":0.04,"q":[0,0.5,0,-1.4,0,1.24,0],"finger":0.04,"objects":[[1,1,0.5,0.05,0.02,0,0,0,1]]})";

std::string error_of(const std::string& text) {
  auto r = parse_motion(text, "m.jsonl");
  return r ? std::string("(accepted)") : r.error().message;
}

}  // namespace

TEST(MotionRecord, ReadBackFramesDrawTheSameSceneAsTheWorldDid) {
  auto w = make_world();
  const int id = w->spawn_object("place", at(0.5, 0.05, 0.0205));
  ASSERT_GE(id, 0);
  const std::string path = output_dir("motion_record.jsonl");
  std::filesystem::create_directories(output_dir(""));
  // The fingers close, the arm is pushed down from 0.1 s on, the cube settles.
  MotionRecorder rec(path, *w, 50.0);
  WorldScene live(*w);
  std::vector<std::vector<Eigen::Isometry3d>> expected;  // the drawables' poses at each sample
  w->set_gripper(ersa::ToolState::Closed);
  for (int k = 0; k < 400; ++k) {
    if (k == 100) w->apply_flange_force(Eigen::Vector3d(0, 0, -20), w->X_world_flange().translation());
    const int before = rec.frames();
    rec.sample(*w);
    if (rec.frames() > before) {
      live.update(*w);
      expected.emplace_back();
      for (const auto& d : live.scene().drawables) expected.back().push_back(d.X_world_drawable);
    }
    w->step();
  }
  ASSERT_TRUE(rec.close()) << rec.error();
  EXPECT_EQ(rec.frames(), 20);  // 0.4 s at 50 Hz
  auto m = read_motion_file(path);
  ASSERT_TRUE(m) << m.error().message;
  ASSERT_EQ(m->frames.size(), expected.size());
  EXPECT_EQ(m->rate_hz, 50.0);
  EXPECT_EQ(m->joints.front(), "lwr_a1");
  EXPECT_EQ(m->classes, (std::vector<std::string>{"dip", "place"}));
  for (std::size_t k = 1; k < m->frames.size(); ++k) EXPECT_NEAR(m->frames[k].t - m->frames[k - 1].t, 0.02, 1e-9);
  WorldScene replay(*w);
  double worst = 0;
  for (std::size_t k = 0; k < expected.size(); ++k) {
    replay.update(*w, m->frames[k]);
    ASSERT_EQ(replay.scene().drawables.size(), expected[k].size());
    for (std::size_t i = 0; i < expected[k].size(); ++i) {
      const auto& X = replay.scene().drawables[i].X_world_drawable;
      worst = std::max(worst, (X.translation() - expected[k][i].translation()).norm());
      worst = std::max(worst, (X.linear() - expected[k][i].linear()).cwiseAbs().maxCoeff());
    }
  }
  // Joint angles and poses are written to 1e-6: a link 1 m out moves by some 1e-6 m.
  EXPECT_LT(worst, 2e-5);
  // Lookup: the last frame at or before t.
  EXPECT_EQ(&m->at(-1.0), &m->frames.front());
  EXPECT_EQ(&m->at(m->frames[3].t + 0.01), &m->frames[3]);
  EXPECT_EQ(&m->at(1e9), &m->frames.back());
}

TEST(MotionRecord, TheWorldIsSampledAtTheRateNotAtEveryCall) {
  auto w = make_world();
  const std::string path = output_dir("motion_rate.jsonl");
  MotionRecorder rec(path, *w, 25.0);
  for (int k = 0; k < 1000; ++k) {  // 1 s of 1 ms steps
    rec.sample(*w);
    w->step();
  }
  ASSERT_TRUE(rec.close());
  EXPECT_EQ(rec.frames(), 25);
  EXPECT_THROW(MotionRecorder(output_dir("bad_rate.jsonl"), *w, 0.0), std::runtime_error);
  EXPECT_THROW(MotionRecorder("/nonexistent-dir/x.jsonl", *w, 10.0), std::runtime_error);
}

TEST(MotionRecord, BrokenFilesAreRefusedWithTheLineAndField) {
  const std::string h = kHeader, f = kFrame;
  ASSERT_EQ(error_of(h + "\n" + f + "\n"), "(accepted)");
  struct Case {
    std::string text, expect;
  };
  const std::vector<Case> cases = {
      {"", "empty"},
      {h + "\n", "no frames"},
      {f + "\n", "m.jsonl:1: type: the first line must be the header"},
      {R"({"type":"header","version":2,"rate_hz":25,"joints":[],"classes":[]})" "\n" + f, "m.jsonl:1: version: expected 1, got 2"},
      {R"({"type":"header","version":1,"rate_hz":-5,"joints":["a"],"classes":["c"]})" "\n" + f, "m.jsonl:1: rate_hz: out of range"},
      {R"({"type":"header","version":1,"rate_hz":5,"joints":["a","b"],"classes":["c"]})" "\n" + f, "m.jsonl:1: joints: expected the 7 arm joints"},
      {h + "\n{not json\n", "m.jsonl:2: line: not JSON"},
      {h + "\n" + f + "\n" + f + "\n", "m.jsonl:3: t: not after the previous frame's"},
      {h + "\n" R"({"t":1,"q":[0,0,0],"finger":0,"objects":[]})", "m.jsonl:2: q: expected 7 entries, got 3"},
      {h + "\n" R"({"t":1,"q":[0,0,0,0,0,0,"x"],"finger":0,"objects":[]})", "m.jsonl:2: q[6]: expected a number, got string"},
      {h + "\n" R"({"t":1,"q":[0,0,0,0,0,0,0],"objects":[]})", "m.jsonl:2: finger: missing"},
      {h + "\n" R"({"t":1,"q":[0,0,0,0,0,0,0],"finger":3,"objects":[]})", "m.jsonl:2: finger: out of range"},
      {h + "\n" R"({"t":1,"q":[0,0,0,0,0,0,0],"finger":0,"objects":[[1,7,0,0,0,0,0,0,1]]})", "m.jsonl:2: objects[0][1] (class): no class 7"},
      {h + "\n" R"({"t":1,"q":[0,0,0,0,0,0,0],"finger":0,"objects":[[1,0,0,0,0,0,0,0,3]]})", "m.jsonl:2: objects[0]: orientation is not a unit quaternion"},
      {h + "\n" R"({"t":1,"q":[0,0,0,0,0,0,0],"finger":0,"objects":[[-1,0,0,0,0,0,0,0,1]]})", "m.jsonl:2: objects[0][0] (id): out of range"},
      {h + "\n" R"({"t":1e400,"q":[0,0,0,0,0,0,0],"finger":0,"objects":[]})", "m.jsonl:2: line: not JSON"},
      {h + "\n[1,2]", "m.jsonl:2: line: expected an object"},
  };
  for (const auto& c : cases) {
    const std::string e = error_of(c.text);
    EXPECT_NE(e.find(c.expect), std::string::npos) << "input:\n" << c.text << "\nerror: " << e;
  }
  auto missing = read_motion_file("/nonexistent/motion.jsonl");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("cannot open /nonexistent/motion.jsonl"), std::string::npos);
}
