#include "operator/gesture_motion.hpp"

#include <algorithm>
#include <cmath>

namespace ersa::op {

PerformedGesture append_gesture(HandPath& path, GestureKind kind, const GestureStyle& st, Rng& rng,
                                const Eigen::Vector3d& circle_center, bool botch) {
  PerformedGesture g;
  g.kind = kind;
  g.t_start = path.end_time();
  g.botched = botch;
  const double sl = st.sloppiness;
  auto amp = [&](double mean) { return st.amplitude_spread > 0 ? rng.spread(mean, st.amplitude_spread * mean) : mean; };
  auto tim = [&](double mean) { return st.timing_spread > 0 ? rng.spread(mean, st.timing_spread * mean) : mean; };
  switch (kind) {
    case GestureKind::PinDown:
    case GestureKind::PinUp: {
      double depth = std::clamp(amp(st.pin_depth_m), 0.014, 0.09);
      if (botch) {
        g.botch = "too shallow";
        depth = rng.uniform(0.003, 0.006);
      }
      const double t_out = std::clamp(tim(st.pin_time_s), 0.18, 0.9), t_back = std::clamp(tim(st.pin_time_s), 0.18, 0.9);
      const double dwell = rng.uniform(0.0, 0.06);
      const double ang = rng.uniform(0.0, 2.0 * M_PI);
      const Eigen::Vector3d lateral = sl * rng.uniform(0.0, 0.12) * depth * Eigen::Vector3d(std::cos(ang), std::sin(ang), 0);
      const double ang2 = rng.uniform(0.0, 2.0 * M_PI);
      const Eigen::Vector3d end = sl * rng.uniform(0.0, 0.10) * depth * Eigen::Vector3d(std::cos(ang2), std::sin(ang2), 0);
      path.pin(kind == GestureKind::PinDown ? depth : -depth, t_out, dwell, t_back, lateral, end);
      g.amplitude = depth;
      break;
    }
    case GestureKind::TwistCw:
    case GestureKind::TwistCcw: {
      double angle = std::clamp(amp(st.twist_angle_rad), 0.38, 1.2);
      if (botch) {
        g.botch = "too small";
        angle = rng.uniform(0.08, 0.14);
      }
      const double t_out = std::clamp(tim(st.twist_time_s), 0.2, 1.0), t_back = std::clamp(tim(st.twist_time_s), 0.2, 1.0);
      const double ret = sl * rng.uniform(-0.10, 0.10);
      path.twist(kind == GestureKind::TwistCw ? angle : -angle, t_out, rng.uniform(0.0, 0.06), t_back, ret);
      g.amplitude = angle;
      break;
    }
    case GestureKind::Circle: {
      const double r = std::clamp(amp(st.circle_radius_m), 0.035, 0.10);
      double turns = std::clamp(rng.spread(st.circle_turns, 0.025), 0.97, 1.07);
      if (botch) {
        g.botch = "not closed";
        turns = rng.uniform(0.55, 0.68);
      }
      const double T = std::clamp(tim(st.circle_time_s), 1.0, 4.0);
      // Move out to the rim first (part of the gesture's motion: the hand is over the target).
      const Eigen::Vector3d p0 = path.end_target().p_world_tcp;
      const double a0 = rng.uniform(0.0, 2.0 * M_PI);
      const Eigen::Vector3d rim(circle_center.x() + r * std::cos(a0), circle_center.y() + r * std::sin(a0), p0.z());
      path.reach(rim, path.end_target().yaw, HandPath::reach_duration((rim - p0).norm(), 0.15, 0.35));
      path.hold(rng.uniform(0.75, 0.95));  // settle on the rim: the circle starts from a standstill
      g.t_start = path.end_time();
      path.circle(Eigen::Vector3d(circle_center.x(), circle_center.y(), p0.z()), turns, T,
                  rng.chance(0.5) ? 1 : -1, 1.0 + sl * rng.uniform(-0.15, 0.15));
      g.amplitude = r;
      break;
    }
    case GestureKind::Guiding: break;
  }
  g.t_end = path.end_time();
  g.duration = g.t_end - g.t_start;
  return g;
}

}  // namespace ersa::op
