// The interface gestures (point, lift twice, tap twice, wiggle): recognized when an interface
// uses them, at no cost to the paper's five, and never reported when it does not.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <string>

#include "ersa/recognizer.hpp"
#include "gesture_generator.hpp"

namespace ersa {
namespace {

using testing::GestureGenerator;
using testing::Trajectory;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

std::vector<GestureEvent> run(const std::vector<MotionSample>& samples, GestureSet gestures) {
  GestureRecognizer rec(RecognizerConfig{}, gestures);
  std::vector<GestureEvent> events;
  for (const MotionSample& s : samples)
    for (auto& e : rec.push(s)) events.push_back(std::move(e));
  for (auto& e : rec.finish()) events.push_back(std::move(e));
  return events;
}

constexpr GestureKind kPaper[] = {GestureKind::PinDown, GestureKind::PinUp, GestureKind::TwistCw, GestureKind::TwistCcw,
                                  GestureKind::Circle};
constexpr GestureKind kInterface[] = {GestureKind::Point, GestureKind::LiftTwice, GestureKind::TapTwice, GestureKind::Wiggle};

// Gripper down at p0, still 1 s, then f(s) over `duration` (TCP offset, tool tilt about world x,
// last-joint offset), still 1.5 s. No noise.
struct Offset {
  Eigen::Vector3d dp = Eigen::Vector3d::Zero();
  double tilt = 0;
  double dq = 0;
};
std::vector<MotionSample> scripted(double duration, const std::function<Offset(double)>& f, double rate = 500) {
  const Eigen::Vector3d p0(0.5, 0.05, 0.3);
  const Eigen::Matrix3d R_down = Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()).toRotationMatrix();
  std::vector<MotionSample> out;
  const double total = 1.0 + duration + 1.5;
  for (int k = 0; k * (1.0 / rate) <= total; ++k) {
    const double t = k / rate;
    const Offset o = f(std::clamp((t - 1.0) / duration, 0.0, 1.0));
    MotionSample m;
    m.t = t;
    m.X_world_tcp.setIdentity();
    m.X_world_tcp.linear() = Eigen::AngleAxisd(o.tilt, Eigen::Vector3d::UnitX()).toRotationMatrix() * R_down *
                             Eigen::AngleAxisd(o.dq, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    m.X_world_tcp.translation() = p0 + o.dp;
    m.q_last = 0.3 + o.dq;
    out.push_back(m);
  }
  return out;
}
double bump(double s) { return 0.5 * (1 - std::cos(2 * kPi * s)); }
double smooth(double s) { return s * s * s * (10 - 15 * s + 6 * s * s); }  // minimum jerk: from rest to rest

TEST(RecognizerInterface, EveryGestureOnEachClassIsRecognizedAtLeast98Percent) {
  GestureGenerator gen(3101);
  std::map<GestureKind, int> correct;
  std::map<std::pair<GestureKind, GestureKind>, int> confusion;
  const int per_class = 100;
  for (int i = 0; i < per_class; ++i) {
    for (GestureKind k : kPaper) {
      const GestureKind got = testing::predicted_kind(run(gen.gesture(k).samples, GestureSet::all()));
      confusion[{k, got}]++;
      correct[k] += got == k;
    }
    for (GestureKind k : kInterface) {
      const GestureKind got = testing::predicted_kind(run(gen.gesture(k).samples, GestureSet::all()));
      confusion[{k, got}]++;
      correct[k] += got == k;
    }
  }
  std::string table;
  for (const auto& [pair, n] : confusion)
    table += std::string(to_string(pair.first)) + " -> " + std::string(to_string(pair.second)) + ": " + std::to_string(n) + "\n";
  for (GestureKind k : kPaper) EXPECT_GE(correct[k], 98) << to_string(k) << "\n" << table;
  for (GestureKind k : kInterface) EXPECT_GE(correct[k], 98) << to_string(k) << "\n" << table;
}

TEST(RecognizerInterface, ThePaperGesturesLoseNothingWhenEveryGestureIsOn) {
  // The same trials classified with the paper's five and with all nine: never fewer right.
  for (std::uint64_t seed : {11u, 12u}) {
    GestureGenerator a(seed), b(seed);
    std::map<GestureKind, int> classic, all;
    for (int i = 0; i < 60; ++i)
      for (GestureKind k : kPaper) {
        classic[k] += testing::predicted_kind(run(a.gesture(k).samples, GestureSet::classic())) == k;
        all[k] += testing::predicted_kind(run(b.gesture(k).samples, GestureSet::all())) == k;
      }
    for (GestureKind k : kPaper) EXPECT_GE(all[k], classic[k]) << to_string(k) << " seed " << seed;
  }
}

TEST(RecognizerInterface, GuidingGivesAtMostOneFalseGesturePerTenMinutesWithEveryGestureOn) {
  GestureGenerator gen(78);
  const Trajectory traj = gen.guiding(30 * 60.0);
  int false_gestures = 0;
  std::string which;
  for (const GestureEvent& e : run(traj.samples, GestureSet::all()))
    if (e.verdict == SegmentVerdict::Gesture) ++false_gestures, which += std::string(to_string(e.kind)) + " ";
  EXPECT_LE(false_gestures, 3) << which;
}

TEST(RecognizerInterface, WithoutAnInterfaceThatUsesThemTheyAreNeverReported) {
  GestureGenerator gen(404);
  for (int i = 0; i < 30; ++i)
    for (GestureKind k : kInterface)
      for (const GestureEvent& e : run(gen.gesture(k).samples, GestureSet::classic()))
        EXPECT_FALSE(is_interface_gesture(e.kind)) << to_string(k) << " reported as " << to_string(e.kind);
  // A tap twice with the paper's interface is one pin down (depth, drift and return are a pin's).
  const auto tap = scripted(1.2, [](double s) { return Offset{Eigen::Vector3d(0, 0, -0.03 * bump(2 * s)), 0, 0}; });
  EXPECT_EQ(testing::predicted_kind(run(tap, GestureSet::classic())), GestureKind::PinDown);
  EXPECT_EQ(testing::predicted_kind(run(tap, GestureSet::all())), GestureKind::TapTwice);
}

TEST(RecognizerInterface, EachOnlyWhereItIsInUse) {
  const auto tap = scripted(1.2, [](double s) { return Offset{Eigen::Vector3d(0, 0, -0.03 * bump(2 * s)), 0, 0}; });
  GestureSet only_wiggle = GestureSet::classic();
  only_wiggle.add(GestureKind::Wiggle);
  EXPECT_EQ(testing::predicted_kind(run(tap, only_wiggle)), GestureKind::PinDown);
  GestureSet only_tap = GestureSet::classic();
  only_tap.add(GestureKind::TapTwice);
  EXPECT_EQ(testing::predicted_kind(run(tap, only_tap)), GestureKind::TapTwice);
}

TEST(RecognizerInterface, FeaturesCountExcursionsAndLobes) {
  const auto lift = scripted(1.4, [](double s) { return Offset{Eigen::Vector3d(0, 0, 0.025 * bump(2 * s)), 0, 0}; });
  auto ev = run(lift, GestureSet::all());
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, GestureKind::LiftTwice);
  EXPECT_EQ(ev[0].features.humps, 2);
  EXPECT_EQ(ev[0].features.dips, 0);
  EXPECT_NEAR(ev[0].features.height_m, 0.025, 1e-3);

  const auto wiggle = scripted(1.5, [](double s) { return Offset{{}, 0, 0.4 * std::sin(3 * kPi * smooth(s))}; });
  ev = run(wiggle, GestureSet::all());
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, GestureKind::Wiggle);
  EXPECT_EQ(ev[0].features.twist_lobes, 3);

  const auto nod = scripted(0.8, [](double s) { return Offset{{}, 35 * kDeg * bump(s), 0}; });
  ev = run(nod, GestureSet::all());
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, GestureKind::Point);
  EXPECT_NEAR(ev[0].features.tilt_rad, 35 * kDeg, 0.5 * kDeg);
  EXPECT_LT(ev[0].features.tilt_return_rad, 1 * kDeg);
}

TEST(RecognizerInterface, NearMissesSayWhatWasMissing) {
  struct Case {
    const char* what;
    double duration;
    std::function<Offset(double)> f;
    GestureKind kind;
    const char* reason;
  };
  const Case cases[] = {
      {"a wiggle with two lobes", 1.0, [](double s) { return Offset{{}, 0, 0.4 * std::sin(2 * kPi * smooth(s))}; }, GestureKind::Wiggle,
       "wiggle rejected: lobes 2 below minimum 3"},
      {"too small a nod", 0.8, [](double s) { return Offset{{}, 15 * kDeg * bump(s), 0}; }, GestureKind::Point,
       "point rejected: tilt 15 deg below minimum 25 deg"},
      {"a shallow tap twice", 0.8, [](double s) { return Offset{Eigen::Vector3d(0, 0, -0.008 * bump(2 * s)), 0, 0}; },
       GestureKind::TapTwice, "tap_twice rejected: depth 7."},  // the stored path's lowest point (20 ms grid)
  };
  for (const Case& c : cases) {
    const auto ev = run(scripted(c.duration, c.f), GestureSet::all());
    ASSERT_EQ(ev.size(), 1u) << c.what;
    EXPECT_EQ(ev[0].verdict, SegmentVerdict::Rejected) << c.what;
    EXPECT_EQ(ev[0].kind, c.kind) << c.what;
    EXPECT_EQ(ev[0].reason.rfind(c.reason, 0), 0u) << c.what << ": " << ev[0].reason;
  }
  // Made halfway, each is the paper gesture it resembles, not almost itself.
  const auto one_tap = scripted(0.6, [](double s) { return Offset{Eigen::Vector3d(0, 0, -0.03 * bump(s)), 0, 0}; });
  auto ev = run(one_tap, GestureSet::all());
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].verdict, SegmentVerdict::Gesture);
  EXPECT_EQ(ev[0].kind, GestureKind::PinDown);
  ev = run(scripted(0.8, [](double s) { return Offset{{}, 0, 0.5 * bump(s)}; }), GestureSet::all());
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, GestureKind::TwistCw);
}

TEST(RecognizerInterface, GestureSetsAndNames) {
  EXPECT_FALSE(GestureSet::classic().has(GestureKind::Point));
  EXPECT_TRUE(GestureSet::classic().has(GestureKind::Circle));
  for (GestureKind k : kInterface) {
    EXPECT_TRUE(GestureSet::all().has(k));
    EXPECT_TRUE(is_interface_gesture(k));
    EXPECT_EQ(gesture_kind_from_string(to_string(k)), k);
  }
  for (GestureKind k : kPaper) EXPECT_FALSE(is_interface_gesture(k));
}

}  // namespace
}  // namespace ersa
