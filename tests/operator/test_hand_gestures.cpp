// Physically produced gestures: the hand (a spring-damper wrench on the flange of the arm in
// guiding mode) performs each gesture; the real GestureRecognizer, fed with forward kinematics of
// the world's joint states at 200 Hz, must recognize what the operator intended.
#include "ersa_source_dir.hpp"
#include <gtest/gtest.h>

#include <cstdio>
#include <map>

#include "ersa/recognizer.hpp"
#include "operator/gesture_motion.hpp"
#include "operator/guiding_driver.hpp"
#include "task/task_run.hpp"
#include "task/scenario_yaml.hpp"
#include "world/world.hpp"

namespace ersa::op {
namespace {

task::Scenario study() {
  auto s = task::load_scenario_file(std::string(ERSA_SOURCE_DIR) + "/scenarios/dip_or_place.yaml");
  if (!s) throw std::runtime_error(s.error().message);
  return *s;
}

struct Tally {
  int intended = 0, correct = 0, false_gestures = 0;
  std::map<std::string, int> confusion;  // "intent->recognized"
  double max_tilt = 0, max_translation_twist = 0;
};

// One gesture session: reach to a place, rest, gesture, rest; `n` gestures cycling the kinds.
// `rest_after` is the range of the rest between a gesture's end and the next reach.
const std::vector<GestureKind> kPaperKinds = {GestureKind::PinDown, GestureKind::PinUp, GestureKind::TwistCw,
                                             GestureKind::TwistCcw, GestureKind::Circle};

void gesture_session(std::uint64_t seed, const GestureStyle& style, int n, Tally& tally,
                     std::pair<double, double> rest_after = {0.7, 1.1}, const std::vector<GestureKind>& kinds = kPaperKinds,
                     GestureSet gestures = GestureSet::classic()) {
  auto w = world::World::create(study());
  ASSERT_TRUE(w) << w.error().message;
  world::World& world = **w;
  const auto scenario = study();
  ::task::TaskRun task(world, scenario);  // objects arrive as in a session
  auto q0 = guiding_posture(world.robot_model(), world.X_world_base(), {0.45, 0.0, 0.45}, M_PI);
  ASSERT_TRUE(q0);
  world.reset_arm(*q0);
  world.arm_guiding();
  Hand hand;
  GuidingDriver driver(world, hand, 0.005);
  TcpKinematics fk(world.robot_model(), world.X_world_base());
  GestureRecognizer rec(RecognizerConfig{}, gestures);
  std::vector<GestureEvent> events;
  auto sample = [&](const world::World& wd) {
    MotionSample s{wd.time(), fk.X_world_tcp(wd.q()), wd.q()[6]};
    for (auto& e : rec.push(s)) events.push_back(e);
  };
  Rng rng(seed);
  HandTarget start = target_at(world.X_world_tcp());
  start.yaw = M_PI;
  HandPath path(start, world.time(), TremorConfig{}, seed * 7 + 1);
  path.hold(1.0);
  const std::vector<Eigen::Vector3d> places = {
      {0.50, 0.05, 0.30}, {0.36, 0.38, 0.22}, {0.33, -0.33, 0.22}, {0.55, -0.10, 0.42}, {0.47, 0.20, 0.17}, {0.42, -0.42, 0.25}};
  std::vector<PerformedGesture> performed;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p = places[rng.next() % places.size()] + Eigen::Vector3d(rng.uniform(-0.03, 0.03), rng.uniform(-0.03, 0.03), 0);
    const double d = (p - path.end_target().p_world_tcp).norm();
    path.reach(p, M_PI + rng.uniform(-0.4, 0.4), HandPath::reach_duration(d, rng.uniform(0.3, 0.6)));
    path.hold(rng.uniform(1.0, 1.4));  // the arm settles (orientation last), then a standstill
    performed.push_back(append_gesture(path, kinds[std::size_t(i) % kinds.size()], style, rng, p));
    path.hold(rng.uniform(rest_after.first, rest_after.second));
  }
  driver.run_until(path.end_time(), &path, sample);
  for (auto& e : rec.finish()) events.push_back(e);

  std::vector<bool> used(events.size(), false);
  for (const auto& g : performed) {
    ++tally.intended;
    std::string got = "none";
    for (std::size_t k = 0; k < events.size(); ++k) {
      const auto& e = events[k];
      if (e.verdict != SegmentVerdict::Gesture) continue;
      if (e.t_end < g.t_start - 0.1 || e.t_start > g.t_end + 0.3) continue;
      used[k] = true;
      got = std::string(to_string(e.kind));
      if (e.kind == GestureKind::TwistCw || e.kind == GestureKind::TwistCcw)
        tally.max_translation_twist = std::max(tally.max_translation_twist, e.features.translation_m);
      tally.max_tilt = std::max(tally.max_tilt, e.features.tilt_rad);
    }
    if (got == to_string(g.kind)) ++tally.correct;
    else {
      // Say why, for tuning.
      for (const auto& e : events)
        if (!(e.t_end < g.t_start - 0.1 || e.t_start > g.t_end + 0.3))
          std::printf("  seed %llu t=%.2f-%.2f intent %s: [%.2f %.2f] %s %s %s depth %.1f mm height %.1f twist %.2f dur %.2f dips %d tilt %.2f transl %.1f\n", (unsigned long long)seed, g.t_start, g.t_end,
                      std::string(to_string(g.kind)).c_str(), e.t_start, e.t_end, std::string(to_string(e.verdict)).c_str(),
                      std::string(to_string(e.kind)).c_str(), e.reason.c_str(), 1000*e.features.depth_m, 1000*e.features.height_m, e.features.twist_rad, e.features.duration_s, e.features.dips, e.features.tilt_rad, 1000 * e.features.translation_m);
    }
    tally.confusion[std::string(to_string(g.kind)) + "->" + got]++;
  }
  for (std::size_t k = 0; k < events.size(); ++k)
    if (!used[k] && events[k].verdict == SegmentVerdict::Gesture) ++tally.false_gestures;
}

TEST(PhysicalGestures, RecognizedFromTheWorldsJointStates) {
  Tally tally;
  GestureStyle typical;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) gesture_session(seed, typical, 15, tally);
  GestureStyle novice = typical;
  novice.amplitude_spread = 0.25;
  novice.timing_spread = 0.25;
  novice.sloppiness = 1.5;
  gesture_session(11, novice, 15, tally);
  for (const auto& [k, v] : tally.confusion) std::printf("%-22s %d\n", k.c_str(), v);
  const double acc = double(tally.correct) / tally.intended;
  std::printf("physical gestures: %d/%d correct (%.1f %%), %d false, max tilt %.3f rad, max twist translation %.1f mm\n",
              tally.correct, tally.intended, 100 * acc, tally.false_gestures, tally.max_tilt, 1000 * tally.max_translation_twist);
  EXPECT_GE(acc, 0.98);
  EXPECT_EQ(tally.false_gestures, 0);
}

// A rest of 0.3 s after a gesture must suffice, however the gesture ends (people do not wait
// longer before they reach on). The same sessions with 0.3-0.4 s between a gesture's end and the
// next reach. A circle (seed 3) whose grip turns 9 deg on the way must still count as back home,
// or it merges with the next reach: the home test allows in a motion's secondary dimensions what
// the gestures tolerate there (45/45 here, 180/180 over seeds 1-12, docs/gestures.md). The bound
// allows one miss in the 45.
TEST(PhysicalGestures, AShortRestAfterTheGestureSuffices) {
  Tally tally;
  GestureStyle typical;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) gesture_session(seed, typical, 15, tally, {0.3, 0.4});
  for (const auto& [k, v] : tally.confusion) std::printf("%-22s %d\n", k.c_str(), v);
  const double acc = double(tally.correct) / tally.intended;
  std::printf("physical gestures, 0.3-0.4 s rests after: %d/%d correct (%.1f %%), %d false\n", tally.correct,
              tally.intended, 100 * acc, tally.false_gestures);
  RecordProperty("accuracy_short_rest", std::to_string(acc));
  EXPECT_GE(acc, 0.97);
  EXPECT_EQ(tally.false_gestures, 0);
}

// The interface gestures (point, lift twice, tap twice, wiggle) made through the hand, with all
// nine gestures on (typical and novice styles, 90 gestures): each recognized as what was meant,
// and the paper's five no worse for it.
TEST(PhysicalGestures, InterfaceGesturesRecognizedFromTheWorldsJointStates) {
  const std::vector<GestureKind> all = {GestureKind::PinDown, GestureKind::PinUp, GestureKind::TwistCw, GestureKind::TwistCcw,
                                        GestureKind::Circle, GestureKind::Point, GestureKind::LiftTwice, GestureKind::TapTwice,
                                        GestureKind::Wiggle};
  Tally tally;
  GestureStyle typical;
  for (std::uint64_t seed = 21; seed <= 23; ++seed) gesture_session(seed, typical, 18, tally, {0.7, 1.1}, all, GestureSet::all());
  GestureStyle novice = typical;  // as the paper gestures' test: wider spreads, sloppier
  novice.amplitude_spread = 0.25;
  novice.timing_spread = 0.25;
  novice.sloppiness = 1.5;
  for (std::uint64_t seed = 24; seed <= 25; ++seed) gesture_session(seed, novice, 18, tally, {0.7, 1.1}, all, GestureSet::all());
  for (const auto& [k, v] : tally.confusion) std::printf("%-22s %d\n", k.c_str(), v);
  const double acc = double(tally.correct) / tally.intended;
  std::printf("physical gestures, all nine on: %d/%d correct (%.1f %%), %d false\n", tally.correct, tally.intended, 100 * acc,
              tally.false_gestures);
  RecordProperty("accuracy_all_gestures", std::to_string(acc));
  EXPECT_GE(acc, 0.98);
  EXPECT_EQ(tally.false_gestures, 0);
}

// Made halfway (the virtual operator's confusion error), an interface gesture is the paper
// gesture it resembles: recognized as that, so the participant hears the wrong command.
TEST(PhysicalGestures, AHalfMadeInterfaceGestureIsItsLookAlike) {
  auto w = world::World::create(study());
  ASSERT_TRUE(w) << w.error().message;
  world::World& world = **w;
  auto q0 = guiding_posture(world.robot_model(), world.X_world_base(), {0.45, 0.0, 0.35}, M_PI);
  ASSERT_TRUE(q0);
  world.reset_arm(*q0);
  world.arm_guiding();
  Hand hand;
  GuidingDriver driver(world, hand, 0.005);
  TcpKinematics fk(world.robot_model(), world.X_world_base());
  GestureRecognizer rec(RecognizerConfig{}, GestureSet::all());
  std::vector<GestureEvent> events;
  HandTarget start = target_at(world.X_world_tcp());
  start.yaw = M_PI;
  HandPath path(start, world.time(), TremorConfig{}, 5);
  path.hold(1.2);
  Rng rng(9);
  const GestureKind kinds[] = {GestureKind::LiftTwice, GestureKind::TapTwice, GestureKind::Wiggle};
  for (GestureKind k : kinds) {
    append_gesture(path, k, GestureStyle{}, rng, path.end_target().p_world_tcp, true, gesture_limits(RecognizerConfig{}), true);
    path.hold(1.2);
  }
  driver.run_until(path.end_time(), &path, [&](const world::World& wd) {
    for (auto& e : rec.push({wd.time(), fk.X_world_tcp(wd.q()), wd.q()[6]})) events.push_back(e);
  });
  std::vector<GestureKind> got;
  for (const auto& e : events)
    if (e.verdict == SegmentVerdict::Gesture) got.push_back(e.kind);
  ASSERT_EQ(got.size(), 3u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(got[std::size_t(i)], look_alike(kinds[i])) << to_string(kinds[i]);
}

}  // namespace
}  // namespace ersa::op
