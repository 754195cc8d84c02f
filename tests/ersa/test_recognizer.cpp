#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "ersa/recognizer.hpp"
#include "gesture_generator.hpp"

namespace ersa {
namespace {

using testing::GestureGenerator;
using testing::GeneratorConfig;
using testing::Trajectory;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

std::vector<GestureEvent> run(const std::vector<MotionSample>& samples, const RecognizerConfig& cfg = {}) {
  GestureRecognizer rec(cfg);
  std::vector<GestureEvent> events;
  for (const MotionSample& s : samples) {
    for (auto& e : rec.push(s)) events.push_back(std::move(e));
  }
  for (auto& e : rec.finish()) events.push_back(std::move(e));
  return events;
}

// A hand-made trajectory: gripper pointing down at p0, still for 1 s, then f(s) for `duration`,
// then still for 1.5 s. f gives the TCP offset and the last-joint angle offset. No noise.
std::vector<MotionSample> scripted(double duration, const std::function<std::pair<Eigen::Vector3d, double>(double)>& f,
                                   double rate = 500) {
  const Eigen::Vector3d p0(0.5, 0.05, 0.3);
  const Eigen::Matrix3d R_down = Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()).toRotationMatrix();
  std::vector<MotionSample> out;
  const double total = 1.0 + duration + 1.5;
  for (int k = 0; k * (1.0 / rate) <= total; ++k) {
    const double t = k / rate;
    const double s = std::clamp((t - 1.0) / duration, 0.0, 1.0);
    const auto [dp, dq] = f(s);
    MotionSample m;
    m.t = t;
    m.X_world_tcp.setIdentity();
    m.X_world_tcp.linear() = R_down * Eigen::AngleAxisd(dq, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    m.X_world_tcp.translation() = p0 + dp;
    m.q_last = 0.3 + dq;
    out.push_back(m);
  }
  return out;
}

double bump(double s) { return 0.5 * (1 - std::cos(2 * kPi * s)); }

const GestureEvent* only_segment(const std::vector<GestureEvent>& events) {
  return events.size() == 1 ? &events[0] : nullptr;
}

// ----------------------------------------------------------------------------------------------

TEST(Recognizer, AccuracyAtNominalTremorIsAtLeast98PercentPerClass) {
  GestureGenerator gen(2024);
  const GestureKind classes[] = {GestureKind::PinDown, GestureKind::PinUp, GestureKind::TwistCw, GestureKind::TwistCcw,
                                 GestureKind::Circle};
  std::map<GestureKind, int> correct;
  std::map<std::pair<GestureKind, GestureKind>, int> confusion;
  const int per_class = 100;
  for (int i = 0; i < per_class; ++i) {
    for (GestureKind k : classes) {
      const Trajectory traj = gen.gesture(k);
      const GestureKind got = testing::predicted_kind(run(traj.samples));
      confusion[{k, got}]++;
      if (got == k) correct[k]++;
    }
  }
  for (GestureKind k : classes) {
    EXPECT_GE(correct[k], 98) << to_string(k) << ": " << correct[k] << " of " << per_class;
  }
  for (const auto& [key, n] : confusion) {
    if (key.first != key.second) ADD_FAILURE() << to_string(key.first) << " -> " << to_string(key.second) << ": " << n;
  }
}

TEST(Recognizer, OrdinaryGuidingGivesAtMostOneFalseGesturePerTenMinutes) {
  GestureGenerator gen(77);
  const Trajectory traj = gen.guiding(30 * 60.0);
  ASSERT_GE(traj.duration_s(), 30 * 60.0);
  int false_gestures = 0, segments = 0;
  for (const GestureEvent& e : run(traj.samples)) {
    ++segments;
    if (e.verdict == SegmentVerdict::Gesture) ++false_gestures;
  }
  EXPECT_GT(segments, 200);  // the guiding really was segmented (pauses found)
  EXPECT_LE(false_gestures, 3) << "in " << traj.duration_s() / 60 << " min";
}

TEST(Recognizer, EveryGuidingActionKindIsPlainGuiding) {
  GestureGenerator gen(5);
  int gestures = 0;
  for (int i = 0; i < 200; ++i) {
    for (const GestureEvent& e : run(gen.gesture(GestureKind::Guiding).samples)) gestures += e.verdict == SegmentVerdict::Gesture;
  }
  EXPECT_LE(gestures, 1);
}

TEST(Recognizer, GesturesInASessionAreFoundWithTheirTimes) {
  GestureGenerator gen(99);
  const Trajectory traj = gen.session(25, 15.0);
  const auto events = run(traj.samples);
  int labelled = 0, found = 0;
  for (const testing::Label& l : traj.labels) {
    if (l.kind == GestureKind::Guiding) continue;
    ++labelled;
    for (const GestureEvent& e : events) {
      if (e.verdict == SegmentVerdict::Gesture && e.kind == l.kind && std::abs(e.t_start - l.t_start) < 0.3 &&
          std::abs(e.t_end - l.t_end) < 0.4) {
        ++found;
        break;
      }
    }
  }
  int recognized = 0;
  for (const GestureEvent& e : events) recognized += e.verdict == SegmentVerdict::Gesture;
  EXPECT_EQ(labelled, 25);
  EXPECT_GE(found, 24);
  EXPECT_LE(recognized, found + 1);
}

// The end of a gesture does not depend on how the hand decelerates. Every velocity
// profile, a rest of only 0.3 s, then at once the next motion (a reach with the same profile).
TEST(Recognizer, AShortRestEndsAGestureWhateverTheVelocityProfile) {
  GestureGenerator gen(1601);
  const GestureKind classes[] = {GestureKind::PinDown, GestureKind::PinUp, GestureKind::TwistCw, GestureKind::TwistCcw,
                                 GestureKind::Circle};
  for (testing::Profile prof : testing::kProfiles) {
    testing::GestureOptions o;
    o.profile = prof;
    o.rest_after_s = 0.3;
    for (GestureKind k : classes) {
      int correct = 0;
      for (int i = 0; i < 20; ++i) correct += testing::predicted_kind(run(gen.gesture(k, o).samples)) == k;
      EXPECT_EQ(correct, 20) << testing::to_string(prof) << " " << to_string(k);
    }
  }
}

TEST(Recognizer, GesturesAtTheEdgesOfTheLimitsAreRecognizedWithAShortRest) {
  GestureGenerator gen(1602);
  const GestureKind classes[] = {GestureKind::PinDown, GestureKind::PinUp, GestureKind::TwistCw, GestureKind::TwistCcw,
                                 GestureKind::Circle};
  for (testing::Edge edge : testing::kEdges) {
    for (testing::Profile prof : testing::kProfiles) {
      testing::GestureOptions o;
      o.profile = prof;
      o.edge = edge;
      o.rest_after_s = 0.3;
      for (GestureKind k : classes) {
        int correct = 0;
        for (int i = 0; i < 4; ++i) correct += testing::predicted_kind(run(gen.gesture(k, o).samples)) == k;
        EXPECT_EQ(correct, 4) << testing::to_string(edge) << " " << testing::to_string(prof) << " " << to_string(k);
      }
    }
  }
}

// A noiseless quick pin: one half-wave of a sine (full speed at both ends, 0.24 m/s), a rest of
// 0.3 s, then a reach sideways that starts at full speed. Oracle: the scripted times.
TEST(Recognizer, AnAbruptStopIsTheEndOfTheGestureAndTheFilterStartsAfresh) {
  const double t_pin = 0.4, rest = 0.3, t_reach = 0.5, depth = 0.03;
  const double total = t_pin + rest + t_reach;
  auto f = [&](double s) {
    const double t = s * total;
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    if (t < t_pin) d.z() = -depth * std::sin(kPi * t / t_pin);
    else if (t > t_pin + rest) d.x() = 0.1 * std::min(1.0, (t - t_pin - rest) / t_reach);
    return std::pair{d, 0.0};
  };
  const auto events = run(scripted(total, f));
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].verdict, SegmentVerdict::Gesture);
  EXPECT_EQ(events[0].kind, GestureKind::PinDown);
  EXPECT_NEAR(events[0].features.depth_m, depth, 0.5e-3);
  const double t_stop = 1.0 + t_pin;  // scripted() holds still for 1 s first
  EXPECT_GE(events[0].t_end, t_stop - 0.02);
  EXPECT_LE(events[0].t_end, t_stop + RecognizerConfig{}.end_rest_smoothing_s + 0.02);
  EXPECT_LT(events[0].t_detected, t_stop + rest);  // before the next motion began
  EXPECT_EQ(events[1].verdict, SegmentVerdict::Guiding);  // the reach, on its own
  EXPECT_GT(events[1].t_start, t_stop);

  // The same stop followed by a long rest: one event, and the re-seeded filter does not make
  // the decaying speed of the stop a new motion.
  auto g = [&](double s) { return std::pair{Eigen::Vector3d(0, 0, -depth * std::sin(kPi * std::min(1.0, s * 2.0))), 0.0}; };
  GestureRecognizer rec;
  int n = 0;
  double t_standstill = -1;
  for (const MotionSample& m : scripted(2 * t_pin, g)) {
    n += static_cast<int>(rec.push(m).size());
    if (t_standstill < 0 && n == 1) t_standstill = m.t;
    if (n == 1) EXPECT_TRUE(rec.in_standstill()) << m.t;
  }
  EXPECT_EQ(n, 1);
  EXPECT_LT(t_standstill - t_stop, 0.35);  // the velocity filter alone ends it after ~0.6 s here
  EXPECT_TRUE(rec.finish().empty());
}

// A slow pin (2.7 s, a half-wave of a sine) lingers at its turning point: the velocity filter
// finds a standstill there, but the two halves are classified together.
TEST(Recognizer, ASlowPinIsNotSplitAtItsTurningPoint) {
  auto slow = scripted(2.7, [](double s) { return std::pair{Eigen::Vector3d(0, 0, -0.04 * std::sin(kPi * s)), 0.0}; });
  const auto events = run(slow);
  EXPECT_EQ(testing::predicted_kind(events), GestureKind::PinDown);
  ASSERT_FALSE(events.empty());
  EXPECT_NEAR(events.back().t_start, 1.0, 0.3);  // the merged pin starts where the first half did
  EXPECT_NEAR(events.back().features.depth_m, 0.04, 0.5e-3);
  // Without the merge the halves are two one-way moves.
  RecognizerConfig no_merge;
  no_merge.merge_max_pause_s = 0;
  const auto split = run(slow, no_merge);
  EXPECT_EQ(testing::predicted_kind(split), GestureKind::Guiding);
  EXPECT_GE(split.size(), 2u);
}

TEST(Recognizer, ALongPauseAtTheBottomStillSplitsAPin) {
  // Down 30 mm in 0.4 s, 1.2 s at the bottom, back up in 0.4 s: two one-way moves.
  const double total = 2.0;
  auto f = [&](double s) {
    const double t = s * total;
    const double depth = t < 0.4 ? 0.03 * bump(0.5 * t / 0.4) : (t < 1.6 ? 0.03 : 0.03 * bump(0.5 + 0.5 * (t - 1.6) / 0.4));
    return std::pair{Eigen::Vector3d(0, 0, -depth), 0.0};
  };
  const auto events = run(scripted(total, f));
  EXPECT_EQ(testing::predicted_kind(events), GestureKind::Guiding);
  EXPECT_EQ(events.size(), 2u);
}

TEST(Recognizer, WorksAtOneKilohertz) {
  GeneratorConfig gc;
  gc.rate_hz = 1000;
  GestureGenerator gen(31, gc);
  int wrong = 0;
  for (int i = 0; i < 15; ++i) {
    for (GestureKind k : {GestureKind::PinDown, GestureKind::PinUp, GestureKind::TwistCw, GestureKind::TwistCcw,
                          GestureKind::Circle}) {
      wrong += testing::predicted_kind(run(gen.gesture(k).samples)) != k;
    }
  }
  EXPECT_LE(wrong, 1);
}

TEST(Recognizer, PoseBeforeIsTheStandstillPoseAndTimesMatch) {
  GestureGenerator gen(11);
  for (int i = 0; i < 30; ++i) {
    const Trajectory traj = gen.gesture(GestureKind::PinDown);
    const auto events = run(traj.samples);
    const GestureEvent* e = only_segment(events);
    ASSERT_NE(e, nullptr);
    ASSERT_EQ(e->kind, GestureKind::PinDown);
    const testing::Label& l = traj.labels.at(0);
    // Oracle: the first sample (standstill before the gesture; tremor 0.1-0.3 mm RMS).
    const MotionSample& first = traj.samples.front();
    EXPECT_LT((e->X_world_tcp_before.translation() - first.X_world_tcp.translation()).norm(), 1.0e-3);
    EXPECT_LT(Eigen::AngleAxisd(e->X_world_tcp_before.linear().transpose() * first.X_world_tcp.linear()).angle(), 0.2 * kDeg);
    EXPECT_NEAR(e->q_last_before, first.q_last, 0.1 * kDeg);  // the pin wobbles the wrist by up to 2 deg
    EXPECT_NEAR(e->t_start, l.t_start, 0.25);
    EXPECT_NEAR(e->t_end, l.t_end, 0.35);
    EXPECT_GT(e->t_detected, e->t_end);
    EXPECT_GE(e->confidence, 0.5);
    EXPECT_LE(e->confidence, 1.0);
  }
}

TEST(Recognizer, FeaturesMatchTheScriptedGeometry) {
  // Pin down 30 mm.
  auto pin = run(scripted(1.0, [](double s) { return std::pair{Eigen::Vector3d(0, 0, -0.03 * bump(s)), 0.0}; }));
  ASSERT_NE(only_segment(pin), nullptr);
  EXPECT_EQ(pin[0].kind, GestureKind::PinDown);
  EXPECT_NEAR(pin[0].features.depth_m, 0.03, 0.0005);
  // The standstill means lag the motion by the filter: a bias of a fraction of a millimetre.
  EXPECT_NEAR(pin[0].features.net_displacement_m, 0.0, 0.5e-3);
  // Circle of radius 50 mm, one turn counter-clockwise seen from above, starting at (+r, 0) of its centre.
  auto circle = run(scripted(2.0, [](double s) {
    const double a = 2 * kPi * (s * s * (3 - 2 * s));
    return std::pair{Eigen::Vector3d(0.05 * (std::cos(a) - 1), 0.05 * std::sin(a), 0), 0.0};
  }));
  ASSERT_NE(only_segment(circle), nullptr);
  EXPECT_EQ(circle[0].kind, GestureKind::Circle);
  EXPECT_NEAR(circle[0].features.circle_radius_m, 0.05, 0.001);
  EXPECT_NEAR(circle[0].features.circle_coverage_rad, 2 * kPi, 0.1);
  EXPECT_LT((circle[0].features.circle_center_world.head<2>() - Eigen::Vector2d(0.45, 0.05)).norm(), 0.001);
  // Twist 40 deg.
  auto tw = run(scripted(1.0, [](double s) { return std::pair{Eigen::Vector3d::Zero().eval(), 40 * kDeg * bump(s)}; }));
  ASSERT_NE(only_segment(tw), nullptr);
  EXPECT_NEAR(tw[0].features.twist_rad, 40 * kDeg, 0.5 * kDeg);
}

TEST(Recognizer, ClockwiseMeansClockwiseSeenFromAboveWithTheGripperDown) {
  // Positive last-joint rotation, gripper pointing down: the TCP x axis, projected on the table,
  // turns clockwise as seen from above (negative about world +z).
  const auto samples = scripted(1.0, [](double s) { return std::pair{Eigen::Vector3d::Zero().eval(), 30 * kDeg * bump(s)}; });
  const auto& mid = samples[static_cast<size_t>(samples.size() * 1.5 / 3.5)];  // the middle of the twist
  const Eigen::Vector3d x0 = samples.front().X_world_tcp.linear().col(0);
  const Eigen::Vector3d x1 = mid.X_world_tcp.linear().col(0);
  EXPECT_LT(x0.cross(x1).z(), 0.0);  // clockwise from above
  auto events = run(samples);
  ASSERT_NE(only_segment(events), nullptr);
  EXPECT_EQ(events[0].kind, GestureKind::TwistCw);
  auto ccw = run(scripted(1.0, [](double s) { return std::pair{Eigen::Vector3d::Zero().eval(), -30 * kDeg * bump(s)}; }));
  ASSERT_NE(only_segment(ccw), nullptr);
  EXPECT_EQ(ccw[0].kind, GestureKind::TwistCcw);
  // A robot whose last joint turns the other way flips the sign through the config.
  RecognizerConfig flipped;
  flipped.twist_sign = -1;
  auto f = run(samples, flipped);
  ASSERT_NE(only_segment(f), nullptr);
  EXPECT_EQ(f[0].kind, GestureKind::TwistCcw);
}

TEST(Recognizer, NearGesturesAreRejectedWithTheReason) {
  struct Case {
    const char* name;
    std::vector<MotionSample> samples;
    GestureKind kind;
    const char* reason;
  };
  const std::vector<Case> cases = {
      {"shallow pin", scripted(0.4, [](double s) { return std::pair{Eigen::Vector3d(0, 0, -0.006 * bump(s)), 0.0}; }),
       GestureKind::PinDown, "pin_down rejected: depth 5.8 mm below minimum 10.0 mm"},
      {"pin up not returned",
       scripted(1.0, [](double s) { return std::pair{Eigen::Vector3d(0, 0, 0.03 * bump(s) + 0.015 * s * s * (3 - 2 * s)), 0.0}; }),
       GestureKind::PinUp, "pin_up rejected: return ratio"},
      {"small twist", scripted(0.8, [](double s) { return std::pair{Eigen::Vector3d::Zero().eval(), 8 * kDeg * bump(s)}; }),
       GestureKind::TwistCw, "twist_cw rejected: twist angle 8 deg below minimum 15 deg"},
      {"three-quarter circle",
       scripted(2.0, [](double s) {
         const double a = 1.5 * kPi * (s * s * (3 - 2 * s));
         return std::pair{Eigen::Vector3d(0.05 * (std::cos(a) - 1), 0.05 * std::sin(a), 0), 0.0};
       }),
       GestureKind::Circle, "circle rejected: swept angle 270 deg below minimum 300 deg"},
      {"circle too small",
       scripted(1.5, [](double s) {
         const double a = 2 * kPi * (s * s * (3 - 2 * s));
         return std::pair{Eigen::Vector3d(0.015 * (std::cos(a) - 1), 0.015 * std::sin(a), 0), 0.0};
       }),
       GestureKind::Circle, "circle rejected: radius 15.0 mm below minimum 25.0 mm"},
  };
  for (const Case& c : cases) {
    const auto events = run(c.samples);
    ASSERT_NE(only_segment(events), nullptr) << c.name << ": " << events.size() << " segments";
    EXPECT_EQ(events[0].verdict, SegmentVerdict::Rejected) << c.name;
    EXPECT_EQ(events[0].kind, c.kind) << c.name;
    EXPECT_NE(events[0].reason.find(c.reason), std::string::npos) << c.name << ": " << events[0].reason;
    EXPECT_LT(events[0].confidence, 0.5) << c.name;
  }
}

// A pin too small and slow to leave the standstill (4 mm in 0.65 s: the filtered speed stays below
// the leave speed, mostly below the enter speed too) is still answered as a rejected pin with its
// depth; a slow one-way creep of the same size, a sideways stir, or a pin of about a millimetre
// (within the hand's tremor and drift) is nothing.
TEST(Recognizer, APinTooSmallToLeaveTheStandstillIsRejectedWithItsDepth) {
  const auto shallow = run(scripted(0.65, [](double s) { return std::pair{Eigen::Vector3d(0, 0, -0.004 * bump(s)), 0.0}; }));
  ASSERT_EQ(shallow.size(), 1u);
  EXPECT_EQ(shallow[0].verdict, SegmentVerdict::Rejected);
  EXPECT_EQ(shallow[0].kind, GestureKind::PinDown);
  EXPECT_NE(shallow[0].reason.find("pin_down rejected: depth 3."), std::string::npos) << shallow[0].reason;
  EXPECT_NE(shallow[0].reason.find(" mm below minimum 10.0 mm"), std::string::npos) << shallow[0].reason;
  // Measured from the standstill's pose when the TCP was last within 0.75 mm of it: a small bias.
  EXPECT_NEAR(shallow[0].features.depth_m, 0.004, 0.0003);
  EXPECT_LT(shallow[0].confidence, 0.5);
  const auto up = run(scripted(0.65, [](double s) { return std::pair{Eigen::Vector3d(0, 0, 0.005 * bump(s)), 0.0}; }));
  ASSERT_EQ(up.size(), 1u);
  EXPECT_EQ(up[0].kind, GestureKind::PinUp);
  EXPECT_NE(up[0].reason.find("pin_up rejected: height "), std::string::npos) << up[0].reason;
  EXPECT_NEAR(up[0].features.height_m, 0.005, 0.0003);
  EXPECT_TRUE(run(scripted(0.65, [](double s) { return std::pair{Eigen::Vector3d(0, 0, -0.0012 * bump(s)), 0.0}; })).empty());
  EXPECT_TRUE(run(scripted(0.65, [](double s) { return std::pair{Eigen::Vector3d(0, 0, -0.004 * s * s * (3 - 2 * s)), 0.0}; })).empty());
  EXPECT_TRUE(run(scripted(0.65, [](double s) { return std::pair{Eigen::Vector3d(0.004 * bump(s), 0, 0), 0.0}; })).empty());
}

TEST(Recognizer, FarFromAnyGestureIsPlainGuidingWithoutReason) {
  // A 20 cm reach: nothing like a gesture.
  const auto events = run(scripted(1.5, [](double s) {
    const double m = s * s * s * (10 - 15 * s + 6 * s * s);
    return std::pair{Eigen::Vector3d(0.2 * m, 0, -0.1 * m), 0.0};
  }));
  ASSERT_NE(only_segment(events), nullptr);
  EXPECT_EQ(events[0].verdict, SegmentVerdict::Guiding);
  EXPECT_EQ(events[0].kind, GestureKind::Guiding);
  EXPECT_TRUE(events[0].reason.empty());
}

TEST(Recognizer, MotionLongerThanTheCapIsPlainGuiding) {
  RecognizerConfig cfg;
  cfg.max_segment_duration_s = 2.0;
  // A perfect circle, but slower than the cap allows.
  const auto events = run(scripted(3.0, [](double s) {
    const double a = 2 * kPi * s;
    return std::pair{Eigen::Vector3d(0.05 * (std::cos(a) - 1), 0.05 * std::sin(a), 0), 0.0};
  }), cfg);
  ASSERT_NE(only_segment(events), nullptr);
  EXPECT_EQ(events[0].verdict, SegmentVerdict::Guiding);
  EXPECT_TRUE(events[0].features.truncated);
  EXPECT_NE(events[0].reason.find("cap"), std::string::npos);
}

TEST(Recognizer, HysteresisKeepsASlowCreepInsideTheStandstill) {
  // 15 mm/s is above the enter threshold (10) but below the leave threshold (25): a standstill
  // once entered is not left, so no segment is reported.
  const auto events = run(scripted(2.0, [](double s) { return std::pair{Eigen::Vector3d(0.03 * s, 0, 0), 0.0}; }));
  EXPECT_TRUE(events.empty());
}

TEST(Recognizer, IsDeterministic) {
  auto once = [] {
    GestureGenerator gen(123);
    const Trajectory traj = gen.session(8, 10.0);
    std::string all;
    for (const GestureEvent& e : run(traj.samples)) all += to_json(e).dump() + "\n";
    return all;
  };
  const std::string a = once();
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, once());
}

TEST(Recognizer, RejectsBadInputAndBadConfig) {
  GestureRecognizer rec;
  MotionSample s;
  s.t = 1.0;
  rec.push(s);
  EXPECT_THROW(rec.push(s), std::invalid_argument);  // same time
  s.t = 2.0;
  s.q_last = std::nan("");
  EXPECT_THROW(rec.push(s), std::invalid_argument);

  RecognizerConfig bad;
  bad.standstill_leave_speed_mps = 0.005;  // below the enter threshold: no hysteresis
  EXPECT_THROW(GestureRecognizer{bad}, std::invalid_argument);
  EXPECT_FALSE(validated(bad));

  auto unknown = recognizer_config_from_json(nlohmann::json{{"pin_depth", 0.01}});
  ASSERT_FALSE(unknown);
  EXPECT_NE(unknown.error().message.find("\"pin_depth\""), std::string::npos);
  auto typed = recognizer_config_from_json(nlohmann::json{{"pin_min_depth_m", "deep"}});
  ASSERT_FALSE(typed);
  auto ok = recognizer_config_from_json(nlohmann::json{{"pin_min_depth_m", 0.02}});
  ASSERT_TRUE(ok) << ok.error().message;
  EXPECT_EQ(ok->pin_min_depth_m, 0.02);
  // Round trip of the whole config through JSON.
  auto back = recognizer_config_from_json(to_json(RecognizerConfig{}));
  ASSERT_TRUE(back);
  EXPECT_EQ(to_json(*back), to_json(RecognizerConfig{}));
}

TEST(Recognizer, KindNamesRoundTrip) {
  for (int i = 0; i < kGestureKindCount; ++i) {
    const auto k = static_cast<GestureKind>(i);
    EXPECT_EQ(gesture_kind_from_string(to_string(k)), k);
  }
  EXPECT_FALSE(gesture_kind_from_string("wave"));
}

}  // namespace
}  // namespace ersa
