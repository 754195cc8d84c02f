#include "operator/hand_path.hpp"

#include <algorithm>
#include <cmath>

#include "operator/random.hpp"

namespace ersa::op {

Eigen::Matrix3d HandTarget::R_world_tcp() const {
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()) *
                             Eigen::AngleAxisd(twist, Eigen::Vector3d::UnitZ()))
                                .toRotationMatrix();
  if (tilt == 0.0) return R;
  // About the horizontal axis at right angles to the heading: the tool axis (down) swings towards it.
  const Eigen::Vector3d axis(std::sin(tilt_heading), -std::cos(tilt_heading), 0.0);
  return Eigen::AngleAxisd(tilt, axis).toRotationMatrix() * R;
}

double min_jerk(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
}

HandPath::HandPath(const HandTarget& start, double t0, const TremorConfig& tremor, std::uint64_t seed)
    : start_(start), end_(start), t0_(t0), t_end_(t0) {
  Rng rng(seed);
  for (int c = 0; c < 4; ++c) {
    const double rms = c < 3 ? tremor.rms_m : tremor.rot_rms_rad;
    for (auto& s : tremor_[c]) {
      s.a = rms / std::sqrt(2.5);  // five sinusoids of amplitude a have RMS a sqrt(5/2)
      s.f = rng.uniform(tremor.f_min_hz, tremor.f_max_hz);
      s.phase = rng.uniform(0.0, 2.0 * M_PI);
    }
  }
}

double HandPath::reach_duration(double distance, double peak_speed, double min_duration) {
  return std::max(min_duration, 1.875 * distance / std::max(peak_speed, 1e-3));
}

void HandPath::push(Segment s) {
  s.start = end_;
  s.t0 = t_end_;
  s.t1 = t_end_ + std::max(0.0, s.t1);  // t1 holds the duration until here
  end_ = eval(s, s.t1);
  t_end_ = s.t1;
  segs_.push_back(s);
}

void HandPath::hold(double duration) {
  Segment s{};
  s.kind = Kind::Hold;
  s.t1 = duration;
  push(s);
}

void HandPath::reach(const Eigen::Vector3d& p, double yaw, double duration) {
  Segment s{};
  s.kind = Kind::Reach;
  s.t1 = duration;
  s.goal = end_;
  s.goal.p_world_tcp = p;
  // Turn the short way.
  s.goal.yaw = end_.yaw + std::remainder(yaw - end_.yaw, 2.0 * M_PI);
  push(s);
}

void HandPath::pin(double depth, double t_out, double dwell, double t_back, const Eigen::Vector3d& lateral,
                   const Eigen::Vector3d& end_offset) {
  Segment s{};
  s.kind = Kind::Pin;
  s.a = depth;
  s.t_out = t_out;
  s.dwell = dwell;
  s.t_back = t_back;
  s.lateral = lateral;
  s.end_offset = end_offset;
  s.t1 = t_out + dwell + t_back;
  push(s);
}

void HandPath::twist(double angle, double t_out, double dwell, double t_back, double return_error) {
  Segment s{};
  s.kind = Kind::Twist;
  s.a = angle;
  s.t_out = t_out;
  s.dwell = dwell;
  s.t_back = t_back;
  s.ret = return_error;
  s.t1 = t_out + dwell + t_back;
  push(s);
}

void HandPath::nod(double angle, double heading, double t_out, double dwell, double t_back, double return_error) {
  Segment s{};
  s.kind = Kind::Nod;
  s.a = angle;
  s.heading = heading;
  s.t_out = t_out;
  s.dwell = dwell;
  s.t_back = t_back;
  s.ret = return_error;
  s.t1 = t_out + dwell + t_back;
  push(s);
}

void HandPath::pins(double depth, int count, double duration, const Eigen::Vector3d& lateral) {
  Segment s{};
  s.kind = Kind::Pins;
  s.a = depth;
  s.count = std::max(1, count);
  s.lateral = lateral;
  s.t1 = duration;
  push(s);
}

void HandPath::wiggle(double angle, int lobes, double duration) {
  Segment s{};
  s.kind = Kind::Wiggle;
  s.a = angle;
  s.count = std::max(1, lobes);
  s.t1 = duration;
  push(s);
}

void HandPath::circle(const Eigen::Vector3d& center, double turns, double duration, int direction, double aspect) {
  Segment s{};
  s.kind = Kind::Circle;
  s.center = center;
  const Eigen::Vector2d d = (end_.p_world_tcp - center).head<2>();
  s.r = d.norm();
  s.phi0 = std::atan2(d.y(), d.x());
  s.turns = turns;
  s.dir = direction >= 0 ? 1 : -1;
  s.aspect = aspect;
  s.t1 = duration;
  push(s);
}

HandTarget HandPath::eval(const Segment& s, double t) const {
  HandTarget h = s.start;
  const double T = s.t1 - s.t0;
  const double tau = t - s.t0;
  switch (s.kind) {
    case Kind::Hold: break;
    case Kind::Reach: {
      const double u = min_jerk(T > 0 ? tau / T : 1.0);
      h.p_world_tcp = s.start.p_world_tcp + u * (s.goal.p_world_tcp - s.start.p_world_tcp);
      h.yaw = s.start.yaw + u * (s.goal.yaw - s.start.yaw);
      break;
    }
    case Kind::Nod: {
      double e;
      if (tau < s.t_out) e = min_jerk(tau / s.t_out);
      else if (tau < s.t_out + s.dwell) e = 1.0;
      else e = 1.0 - (1.0 - s.ret) * min_jerk((tau - s.t_out - s.dwell) / s.t_back);
      h.tilt = e * s.a;
      h.tilt_heading = s.heading;
      // Exactly upright at the end when nothing is left over (no tilt term at all).
      if (h.tilt == 0.0) h.tilt_heading = 0.0;
      break;
    }
    case Kind::Pins: {
      // Each excursion a half sine in time, the same for each. From rest and back to rest it is
      // sin^2 (smooth); between two excursions the hand bounces: it swings a quarter of the depth
      // past the start and straight into the next excursion, so the arm (which lags the hand)
      // comes back to the start without stopping there. A person tapping twice does not rest
      // between the taps; sin^2 there would make the arm dwell at the start long enough to end
      // the motion after the first, and a bounce that only reaches the start leaves the arm short
      // of it.
      constexpr double kBounce = 0.25;
      const double u = T > 0 ? tau / T : 1.0;
      const double x = std::clamp(u, 0.0, 1.0) * s.count;
      const int k = std::min(static_cast<int>(x), s.count - 1);
      const double v = x - k, sv = std::sin(M_PI * v);
      const bool outer = (k == 0 && v < 0.5) || (k == s.count - 1 && v >= 0.5);
      const double e = outer ? sv * sv : (1.0 + kBounce) * sv - kBounce;
      h.p_world_tcp = s.start.p_world_tcp + e * (Eigen::Vector3d(0, 0, -s.a) + s.lateral);
      break;
    }
    case Kind::Wiggle: {
      const double u = T > 0 ? tau / T : 1.0;
      h.twist = s.start.twist + s.a * std::sin(M_PI * s.count * min_jerk(u));
      break;
    }
    case Kind::Pin:
    case Kind::Twist: {
      // Excursion e(t): 0 -> 1 (out), 1 (dwell), 1 -> ret (back); overall progress for the drift.
      double e;
      if (tau < s.t_out) e = min_jerk(tau / s.t_out);
      else if (tau < s.t_out + s.dwell) e = 1.0;
      else e = 1.0 - (1.0 - (s.kind == Kind::Twist ? s.ret : 0.0)) * min_jerk((tau - s.t_out - s.dwell) / s.t_back);
      const double g = min_jerk(T > 0 ? tau / T : 1.0);
      if (s.kind == Kind::Pin) {
        h.p_world_tcp = s.start.p_world_tcp + e * (Eigen::Vector3d(0, 0, -s.a) + s.lateral) + g * s.end_offset;
      } else {
        h.twist = s.start.twist + e * s.a;
      }
      break;
    }
    case Kind::Circle: {
      const double u = min_jerk(T > 0 ? tau / T : 1.0);
      const double dphi = s.dir * 2.0 * M_PI * s.turns * u;
      const Eigen::Vector3d e1(std::cos(s.phi0), std::sin(s.phi0), 0.0), e2(-std::sin(s.phi0), std::cos(s.phi0), 0.0);
      h.p_world_tcp = Eigen::Vector3d(s.center.x(), s.center.y(), s.start.p_world_tcp.z()) +
                      s.r * (std::cos(dphi) * e1 + s.aspect * std::sin(dphi) * e2);
      break;
    }
  }
  return h;
}

HandTarget HandPath::nominal(double t) const {
  if (segs_.empty() || t <= t0_) return start_;
  if (t >= t_end_) return end_;
  if (cursor_ >= segs_.size() || segs_[cursor_].t0 > t) cursor_ = 0;
  while (cursor_ + 1 < segs_.size() && segs_[cursor_].t1 < t) ++cursor_;
  return eval(segs_[cursor_], t);
}

HandTarget HandPath::at(double t) const {
  HandTarget h = nominal(t);
  for (int c = 0; c < 4; ++c) {
    double v = 0;
    for (const auto& s : tremor_[c]) v += s.a * std::sin(2.0 * M_PI * s.f * t + s.phase);
    if (c < 3) h.p_world_tcp[c] += v;
    else h.twist += v;
  }
  return h;
}

}  // namespace ersa::op
