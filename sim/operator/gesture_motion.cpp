#include "operator/gesture_motion.hpp"

#include <algorithm>
#include <cmath>

namespace ersa::op {

GestureLimits gesture_limits(const RecognizerConfig& r, const GestureMargins& m) {
  constexpr double kTurn = 2.0 * M_PI;
  const double lo = 1.0 + m.inside, hi = 1.0 - m.inside;
  GestureLimits g{};
  g.pin_depth[0] = lo * r.pin_min_depth_m, g.pin_depth[1] = hi * r.pin_max_depth_m;
  // A pin's duration is out and back: each way is half of it.
  g.pin_time_each_way[0] = 0.5 * lo * r.pin_min_duration_s, g.pin_time_each_way[1] = 0.5 * hi * r.pin_max_duration_s;
  g.twist_angle[0] = lo * r.twist_min_angle_rad, g.twist_angle[1] = hi * r.twist_max_angle_rad;
  g.twist_time_each_way[0] = 0.5 * lo * r.twist_min_duration_s, g.twist_time_each_way[1] = 0.5 * hi * r.twist_max_duration_s;
  g.circle_radius[0] = lo * r.circle_min_radius_m, g.circle_radius[1] = hi * r.circle_max_radius_m;
  g.circle_time[0] = lo * r.circle_min_duration_s, g.circle_time[1] = hi * r.circle_max_duration_s;
  g.circle_turns[0] = (1.0 + m.inside_coverage) * r.circle_min_coverage_rad / kTurn;
  g.circle_turns[1] = (1.0 - m.inside_coverage) * r.circle_max_coverage_rad / kTurn;
  // A window too narrow for the margins collapses to its middle (never an inverted clamp).
  g.point_tilt[0] = lo * r.point_min_tilt_rad, g.point_tilt[1] = hi * r.point_max_tilt_rad;
  g.point_time_each_way[0] = 0.5 * lo * r.point_min_duration_s, g.point_time_each_way[1] = 0.5 * hi * r.point_max_duration_s;
  g.double_pin_time[0] = lo * r.double_pin_min_duration_s, g.double_pin_time[1] = hi * r.double_pin_max_duration_s;
  g.wiggle_angle[0] = lo * r.wiggle_min_angle_rad, g.wiggle_angle[1] = hi * r.wiggle_max_angle_rad;
  g.wiggle_time[0] = lo * r.wiggle_min_duration_s, g.wiggle_time[1] = hi * r.wiggle_max_duration_s;
  for (double* w : {g.pin_depth, g.pin_time_each_way, g.twist_angle, g.twist_time_each_way, g.circle_radius, g.circle_time, g.circle_turns,
                    g.point_tilt, g.point_time_each_way, g.double_pin_time, g.wiggle_angle, g.wiggle_time})
    if (w[0] > w[1]) w[0] = w[1] = 0.5 * (w[0] + w[1]);
  for (int i = 0; i < 2; ++i) {
    g.botch_pin_depth[i] = m.botch_pin_depth[i] * r.pin_min_depth_m;
    g.botch_twist_angle[i] = m.botch_twist_angle[i] * r.twist_min_angle_rad;
    g.botch_circle_turns[i] = m.botch_circle_coverage[i] * r.circle_min_coverage_rad / kTurn;
    g.botch_point_tilt[i] = m.botch_point_tilt[i] * r.point_min_tilt_rad;
  }
  return g;
}

GestureKind look_alike(GestureKind kind) {
  switch (kind) {
    case GestureKind::LiftTwice: return GestureKind::PinUp;
    case GestureKind::TapTwice: return GestureKind::PinDown;
    case GestureKind::Wiggle: return GestureKind::TwistCw;
    default: return GestureKind::Guiding;
  }
}

PerformedGesture append_gesture(HandPath& path, GestureKind kind, const GestureStyle& st, Rng& rng,
                                const Eigen::Vector3d& circle_center, bool botch, const GestureLimits& lim, bool confuse) {
  if (botch && confuse && look_alike(kind) != GestureKind::Guiding) {
    // Made halfway: the paper gesture it resembles, well made (the recognizer takes it for that).
    PerformedGesture g = append_gesture(path, look_alike(kind), st, rng, circle_center, false, lim);
    g.kind = kind;
    g.botched = true;
    g.botch = "made like a " + std::string(to_string(look_alike(kind)));
    return g;
  }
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
      double depth = std::clamp(amp(st.pin_depth_m), lim.pin_depth[0], lim.pin_depth[1]);
      if (botch) {
        g.botch = "too shallow";
        depth = rng.uniform(lim.botch_pin_depth[0], lim.botch_pin_depth[1]);
      }
      const double t_out = std::clamp(tim(st.pin_time_s), lim.pin_time_each_way[0], lim.pin_time_each_way[1]),
                   t_back = std::clamp(tim(st.pin_time_s), lim.pin_time_each_way[0], lim.pin_time_each_way[1]);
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
      double angle = std::clamp(amp(st.twist_angle_rad), lim.twist_angle[0], lim.twist_angle[1]);
      if (botch) {
        g.botch = "too small";
        angle = rng.uniform(lim.botch_twist_angle[0], lim.botch_twist_angle[1]);
      }
      const double t_out = std::clamp(tim(st.twist_time_s), lim.twist_time_each_way[0], lim.twist_time_each_way[1]),
                   t_back = std::clamp(tim(st.twist_time_s), lim.twist_time_each_way[0], lim.twist_time_each_way[1]);
      const double ret = sl * rng.uniform(-0.10, 0.10);
      path.twist(kind == GestureKind::TwistCw ? angle : -angle, t_out, rng.uniform(0.0, 0.06), t_back, ret);
      g.amplitude = angle;
      break;
    }
    case GestureKind::Circle: {
      const double r = std::clamp(amp(st.circle_radius_m), lim.circle_radius[0], lim.circle_radius[1]);
      // Turns: the profile's mean with a 2.5 % spread, kept inside the coverage limits.
      double turns = std::clamp(rng.spread(st.circle_turns, 0.025), lim.circle_turns[0], lim.circle_turns[1]);
      if (botch) {
        g.botch = "not closed";
        turns = rng.uniform(lim.botch_circle_turns[0], lim.botch_circle_turns[1]);
      }
      const double T = std::clamp(tim(st.circle_time_s), lim.circle_time[0], lim.circle_time[1]);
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
    case GestureKind::Point: {
      double angle = std::clamp(amp(st.point_tilt_rad), lim.point_tilt[0], lim.point_tilt[1]);
      if (botch) {
        g.botch = "too small a nod";
        angle = rng.uniform(lim.botch_point_tilt[0], lim.botch_point_tilt[1]);
      }
      const double t_out = std::clamp(tim(st.point_time_s), lim.point_time_each_way[0], lim.point_time_each_way[1]),
                   t_back = std::clamp(tim(st.point_time_s), lim.point_time_each_way[0], lim.point_time_each_way[1]);
      // Forward or back along the gripper's heading (a wrist nod; sideways would turn the last joint).
      const double heading = path.end_target().yaw + (rng.chance(0.5) ? 0.0 : M_PI);
      path.nod(angle, heading, t_out, rng.uniform(0.0, 0.06), t_back, sl * rng.uniform(-0.10, 0.10));
      g.amplitude = angle;
      break;
    }
    case GestureKind::LiftTwice:
    case GestureKind::TapTwice: {
      double depth = std::clamp(amp(st.pin_depth_m), lim.pin_depth[0], lim.pin_depth[1]);
      if (botch) {
        g.botch = "too shallow";
        depth = rng.uniform(lim.botch_pin_depth[0], lim.botch_pin_depth[1]);
      }
      const double T = std::clamp(tim(st.double_pin_time_s), lim.double_pin_time[0], lim.double_pin_time[1]);
      const double ang = rng.uniform(0.0, 2.0 * M_PI);
      const Eigen::Vector3d lateral = sl * rng.uniform(0.0, 0.12) * depth * Eigen::Vector3d(std::cos(ang), std::sin(ang), 0);
      path.pins(kind == GestureKind::TapTwice ? depth : -depth, 2, T, lateral);
      g.amplitude = depth;
      break;
    }
    case GestureKind::Wiggle: {
      const double angle = std::clamp(amp(st.wiggle_angle_rad), lim.wiggle_angle[0], lim.wiggle_angle[1]);
      int lobes = 3;
      if (botch) {
        g.botch = "too few turns";
        lobes = 2;
      }
      const double T = std::clamp(tim(st.wiggle_time_s), lim.wiggle_time[0], lim.wiggle_time[1]) * lobes / 3.0;
      path.wiggle(rng.chance(0.5) ? angle : -angle, lobes, T);
      g.amplitude = angle;
      break;
    }
    case GestureKind::Guiding: break;
  }
  g.t_end = path.end_time();
  g.duration = g.t_end - g.t_start;
  return g;
}

}  // namespace ersa::op
