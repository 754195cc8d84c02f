#include "operator/session_audit.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "robot/kinematics.hpp"

namespace ersa::op {
namespace {
// A gesture annotation: the intent is a gesture's name (the paper's five and the interface gestures).
bool is_gesture_intent(const std::string& s) {
  const auto k = gesture_kind_from_string(s);
  return k && *k != GestureKind::Guiding;
}
bool overlaps(const GestureEvent& e, const session::Annotation& a) { return !(e.t_end < a.t_start - 0.1 || e.t_start > a.t_end + 0.3); }
}  // namespace

GestureAudit audit_gestures(const session::SessionLog& log, const robot::RobotModel& model,
                            const Eigen::Isometry3d& X_world_base, const RecognizerConfig& config, GestureSet set) {
  robot::RobotData data(model);
  GestureRecognizer recognizer(config, set);
  std::vector<GestureEvent> gestures;
  auto keep = [&](std::vector<GestureEvent> ev) {
    for (auto& e : ev)
      if (e.verdict == SegmentVerdict::Gesture) gestures.push_back(std::move(e));
  };
  // The live session restarts its recognizer after each command that moved the robot by itself
  // (ProgrammingSession::after_command): so does the audit, at the times those were heard.
  std::vector<double> resets;
  for (const auto& e : log.events) {
    if (e.kind != "feedback") continue;
    const std::string fb = e.data.value("feedback", ""), code = e.data.value("code", "");
    if (fb == "run" || (fb == "applied" && (code == "restore" || code == "gripper" || code == "undo" || code == "run")))
      resets.push_back(e.t);
  }
  std::sort(resets.begin(), resets.end());
  std::size_t next_reset = 0;
  for (const auto& s : log.samples) {
    bool reset = false;
    while (next_reset < resets.size() && resets[next_reset] < s.t) reset = true, ++next_reset;
    if (reset) recognizer.reset();
    robot::Vector7d q;
    for (int i = 0; i < 7; ++i) q[i] = s.q[i];
    keep(recognizer.push(MotionSample{s.t, X_world_base * robot::X_base_tcp(model, data, q), s.q[6]}));
  }
  keep(recognizer.finish());

  GestureAudit a;
  std::vector<bool> explained(gestures.size(), false);
  for (const auto& an : log.annotations) {
    if (!is_gesture_intent(an.intent)) continue;
    const bool botched = an.data.value("botched", false);
    std::string got = "none";
    for (std::size_t k = 0; k < gestures.size(); ++k)
      if (overlaps(gestures[k], an)) {
        explained[k] = true;
        got = std::string(to_string(gestures[k].kind));
      }
    if (botched) {
      ++a.botched;
      a.botched_recognized += got == an.intent;
      continue;
    }
    ++a.intended;
    a.recognized += got == an.intent;
    ++a.confusion[an.intent + "->" + got];
  }
  for (bool e : explained) a.false_gestures += !e;
  return a;
}

nlohmann::json to_json(const GestureAudit& a) {
  return {{"intended", a.intended},   {"recognized_as_meant", a.recognized}, {"accuracy", a.accuracy()},
          {"botched", a.botched},     {"botched_recognized", a.botched_recognized},
          {"false_gestures", a.false_gestures}, {"confusion", a.confusion}};
}

nlohmann::json gesture_audit_json(const session::SessionLog& log, const Eigen::Isometry3d& X_world_base,
                                  const RecognizerConfig& config, GestureSet set) {
  try {
    const auto model = robot::RobotModel::load(robot::default_robot_urdf_path());
    return to_json(audit_gestures(log, model, X_world_base, config, set));
  } catch (const std::exception& e) {
    return {{"error", e.what()}};
  }
}

double binomial_two_sided_p(int k, int n, double p) {
  if (n <= 0) return 1.0;
  if (p <= 0) return k == 0 ? 1.0 : 0.0;
  if (p >= 1) return k == n ? 1.0 : 0.0;
  auto pmf = [&](int i) {
    return std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) + i * std::log(p) +
                    (n - i) * std::log1p(-p));
  };
  double lo = 0, hi = 0;  // P(X <= k), P(X > k)
  for (int i = 0; i <= n; ++i) (i <= k ? lo : hi) += pmf(i);
  hi += pmf(k);           // P(X >= k)
  return std::min(1.0, 2.0 * std::min(lo, hi));
}

std::map<std::string, int> logged_errors(const session::SessionLog& log) {
  std::map<std::string, int> n;
  for (const auto& an : log.annotations)
    if (an.intent == "error" && an.data.contains("error") && an.data["error"].is_string()) ++n[an.data["error"].get<std::string>()];
  return n;
}

}  // namespace ersa::op
