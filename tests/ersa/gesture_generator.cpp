#include "gesture_generator.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

namespace ersa::testing {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

double min_jerk(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
}

// Constant acceleration over the first and last `ramp` of [0, 1], constant speed between.
double trapezoid(double s, double ramp = 0.15) {
  s = std::clamp(s, 0.0, 1.0);
  const double v = 1.0 / (1.0 - ramp);  // peak speed (progress per unit s)
  if (s < ramp) return 0.5 * v * s * s / ramp;
  if (s > 1.0 - ramp) return 1.0 - 0.5 * v * (1.0 - s) * (1.0 - s) / ramp;
  return 0.5 * v * ramp + v * (s - ramp);
}

// Progress 0 -> 1 of one stroke. `from_rest` / `to_rest`: whether the stroke starts / ends at
// zero speed under the SineAbrupt profile (a quarter sine wave; the other end at full speed).
double progress(Profile p, double s, bool from_rest, bool to_rest) {
  s = std::clamp(s, 0.0, 1.0);
  switch (p) {
    case Profile::MinJerk: return min_jerk(s);
    case Profile::Trapezoid: return trapezoid(s);
    case Profile::SineAbrupt:
      if (from_rest && to_rest) return min_jerk(s);
      if (to_rest) return std::sin(0.5 * kPi * s);           // full speed at the start
      if (from_rest) return 1.0 - std::cos(0.5 * kPi * s);   // full speed at the end
      return s;                                              // constant speed
  }
  return s;
}

// Smooth 0 -> 1 -> 0 bump over [0, 1].
double bump(double s) { return 0.5 * (1.0 - std::cos(2.0 * kPi * std::clamp(s, 0.0, 1.0))); }

Eigen::Matrix3d rot_z(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

// The nominal hand state: TCP position, tool orientation without the last-joint twist, twist.
struct Nominal {
  Eigen::Vector3d p = Eigen::Vector3d(0.5, 0.0, 0.3);
  Eigen::Matrix3d R_base = Eigen::Matrix3d::Identity();
  double theta = 0.0;  // rotation about the TCP z axis = last joint angle minus its offset
};

}  // namespace

const char* to_string(Profile p) {
  switch (p) {
    case Profile::MinJerk: return "min_jerk";
    case Profile::SineAbrupt: return "sine_abrupt";
    case Profile::Trapezoid: return "trapezoid";
  }
  return "?";
}

const char* to_string(Edge e) {
  switch (e) {
    case Edge::None: return "none";
    case Edge::MinAmplitude: return "min_amplitude";
    case Edge::MaxAmplitude: return "max_amplitude";
    case Edge::MinDuration: return "min_duration";
    case Edge::MaxDuration: return "max_duration";
  }
  return "?";
}

struct GestureGenerator::Impl {
  const GeneratorConfig& cfg;
  std::mt19937_64& rng;
  std::vector<Nominal> nominal;
  std::vector<double> times;
  std::vector<Label> labels;
  Nominal cur;
  double t = 0.0;  // end of the last phase
  double q_offset = 0.0;

  double uniform(double a, double b) { return a + (b - a) * std::uniform_real_distribution<double>(0.0, 1.0)(rng); }
  bool chance(double p) { return uniform(0, 1) < p; }
  Eigen::Vector3d unit_random() {
    std::normal_distribution<double> n(0.0, 1.0);
    Eigen::Vector3d v(n(rng), n(rng), n(rng));
    return v.normalized();
  }
  Eigen::Vector3d horizontal_random() {
    const double a = uniform(-kPi, kPi);
    return Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
  }

  // Appends samples for (t, t + duration] from f(s), s in (0, 1]; the state becomes f(1).
  void phase(double duration, const std::function<Nominal(double)>& f, GestureKind label_kind, bool label) {
    const double dt = 1.0 / cfg.rate_hz;
    const double t0 = t;
    const double t1 = t + duration;
    // Sample times are k * dt for integer k, independent of the phase boundaries.
    long k = static_cast<long>(std::floor(t0 / dt + 1e-9)) + 1;
    for (;; ++k) {
      const double ts = k * dt;
      if (ts > t1 + 1e-12) break;
      nominal.push_back(f((ts - t0) / duration));
      times.push_back(ts);
    }
    cur = f(1.0);
    t = t1;
    if (label) labels.push_back(Label{label_kind, t0, t1});
  }

  void hold(double duration) {
    const Nominal n = cur;
    phase(duration, [n](double) { return n; }, GestureKind::Guiding, false);
  }

  void start_random_pose() {
    cur.p = Eigen::Vector3d(uniform(0.35, 0.65), uniform(-0.4, 0.4), uniform(0.12, 0.45));
    const Eigen::Matrix3d R_down = Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()).toRotationMatrix();
    const double tilt = uniform(0.0, 25.0 * kDeg);
    const Eigen::Vector3d tilt_axis = horizontal_random();
    cur.R_base = Eigen::AngleAxisd(tilt, tilt_axis).toRotationMatrix() * R_down * rot_z(uniform(-kPi, kPi));
    cur.theta = 0.0;
    q_offset = uniform(-1.5, 1.5);
    nominal.push_back(cur);
    times.push_back(0.0);
    t = 0.0;
  }

  void standstill() { hold(uniform(cfg.standstill_min_s, cfg.standstill_max_s)); }

  // ----- gestures -----
  // Edge durations: 10 % inside the documented limits (RecognizerConfig defaults).
  static constexpr double kInside = 0.1;
  // Share of a stroke's nominal duration in which it moves visibly (> 0.5 % of its travel from
  // either end): a minimum-jerk stroke creeps for its first and last 8 %, which no recognizer
  // can see; the shortest edge is 10 % inside the limit in visible duration.
  static double visible_share(Profile p) { return p == Profile::MinJerk ? 0.84 : 1.0; }
  // Smallest amplitudes come with the faster half of the usual durations (a 11 mm pin in 1.2 s
  // peaks below the standstill leave speed, 25 mm/s, and is not a motion at all).
  static double faster_half(double t, double lo, double hi) { return lo + 0.5 * (std::clamp(t, lo, hi) - lo); }
  void edge_strokes(Edge edge, Profile prof, double min_total, double max_total, double& t_out, double& dwell, double& t_back,
                    double lo, double hi) {
    if (edge == Edge::MinAmplitude) {
      t_out = faster_half(t_out, lo, hi);
      t_back = faster_half(t_back, lo, hi);
    } else if (edge == Edge::MinDuration) {
      t_out = t_back = 0.5 * (1.0 + kInside) * min_total / visible_share(prof);
      dwell = 0.0;
    } else if (edge == Edge::MaxDuration) {
      t_out = t_back = 0.5 * (1.0 - kInside) * max_total;
      dwell = 0.0;
    }
  }

  void pin(bool down, Profile prof = Profile::MinJerk, Edge edge = Edge::None) {
    const RecognizerConfig rc;
    double depth = uniform(0.012, 0.05);
    if (edge == Edge::MinAmplitude) depth = (1.0 + kInside) * rc.pin_min_depth_m;
    if (edge == Edge::MaxAmplitude) depth = (1.0 - kInside) * rc.pin_max_depth_m;
    if (edge == Edge::MaxDuration) depth = 0.031 + (depth - 0.012) * (0.05 - 0.031) / (0.05 - 0.012);
    const Eigen::Vector3d dir = (Eigen::Vector3d(0, 0, down ? -1.0 : 1.0) +
                                 std::tan(uniform(0, 12 * kDeg)) * horizontal_random()).normalized();
    const Eigen::Vector3d bottom = cur.p + depth * dir;
    const Eigen::Vector3d end = cur.p + uniform(0.0, 0.15) * depth * unit_random();
    const Eigen::Vector3d side = uniform(0.0, 0.12) * depth * horizontal_random();
    double t_out = uniform(0.25, 0.6), dwell = uniform(0.0, 0.08), t_back = uniform(0.25, 0.6);
    edge_strokes(edge, prof, rc.pin_min_duration_s, rc.pin_max_duration_s, t_out, dwell, t_back, 0.25, 0.6);
    const double wobble = uniform(-2, 2) * kDeg;
    const Nominal n0 = cur;
    const double total = t_out + dwell + t_back;
    const GestureKind kind = down ? GestureKind::PinDown : GestureKind::PinUp;
    phase(total, [=](double s) {
      const double tt = s * total;
      Nominal n = n0;
      if (tt <= t_out) n.p = n0.p + progress(prof, tt / t_out, false, true) * (bottom - n0.p);
      else if (tt <= t_out + dwell) n.p = bottom;
      else n.p = bottom + progress(prof, (tt - t_out - dwell) / t_back, true, false) * (end - bottom);
      n.p += bump(s) * side;
      n.theta = n0.theta + wobble * bump(s);
      return n;
    }, kind, true);
  }

  void twist(bool cw, Profile prof = Profile::MinJerk, Edge edge = Edge::None) {
    const RecognizerConfig rc;
    double magnitude = uniform(20.0, 60.0) * kDeg;
    if (edge == Edge::MinAmplitude) magnitude = (1.0 + kInside) * rc.twist_min_angle_rad;
    if (edge == Edge::MaxAmplitude) magnitude = (1.0 - kInside) * rc.twist_max_angle_rad;
    if (edge == Edge::MaxDuration) magnitude = (40.0 + (magnitude / kDeg - 20.0) * 0.5) * kDeg;
    const double angle = (cw ? 1.0 : -1.0) * magnitude;
    const double ret = angle * uniform(-0.15, 0.15);
    double t_out = uniform(0.3, 0.7), dwell = uniform(0.0, 0.08), t_back = uniform(0.3, 0.7);
    edge_strokes(edge, prof, rc.twist_min_duration_s, rc.twist_max_duration_s, t_out, dwell, t_back, 0.3, 0.7);
    const Eigen::Vector3d shake = uniform(0.0, 0.003) * unit_random();
    const Eigen::Vector3d tilt_axis = horizontal_random();
    const double tilt = uniform(0.0, 3.0) * kDeg;
    const Nominal n0 = cur;
    const double total = t_out + dwell + t_back;
    phase(total, [=](double s) {
      const double tt = s * total;
      Nominal n = n0;
      double a;
      if (tt <= t_out) a = angle * progress(prof, tt / t_out, false, true);
      else if (tt <= t_out + dwell) a = angle;
      else a = angle + (ret - angle) * progress(prof, (tt - t_out - dwell) / t_back, true, false);
      n.theta = n0.theta + a;
      n.p = n0.p + bump(s) * shake;
      n.R_base = Eigen::AngleAxisd(tilt * bump(s), tilt_axis).toRotationMatrix() * n0.R_base;
      return n;
    }, cw ? GestureKind::TwistCw : GestureKind::TwistCcw, true);
  }

  void circle(Profile prof = Profile::MinJerk, Edge edge = Edge::None) {
    const RecognizerConfig rc;
    double r = uniform(0.03, 0.09);
    const double turns = uniform(0.95, 1.08);
    const double dir = chance(0.5) ? 1.0 : -1.0;
    double duration = uniform(1.2, 3.0);
    const double aspect = uniform(0.8, 1.2);
    // Edge radii are of the fitted circle (about the mean of the ellipse's semi-axes).
    if (edge == Edge::MinAmplitude) r = (1.0 + kInside) * rc.circle_min_radius_m * 2.0 / (1.0 + aspect);
    if (edge == Edge::MaxAmplitude) r = (1.0 - kInside) * rc.circle_max_radius_m * 2.0 / (1.0 + aspect);
    if (edge == Edge::MinAmplitude) duration = faster_half(duration, 1.2, 3.0);
    if (edge == Edge::MinDuration) duration = (1.0 + kInside) * rc.circle_min_duration_s / visible_share(prof);
    if (edge == Edge::MaxDuration) {
      duration = (1.0 - kInside) * rc.circle_max_duration_s;
      r = 0.06 + (r - 0.03) * 0.5;
    }
    const double phi0 = uniform(-kPi, kPi);
    const double ell = uniform(-kPi, kPi);  // axis of the ellipse
    const Eigen::Matrix3d plane = Eigen::AngleAxisd(uniform(0, 8 * kDeg), horizontal_random()).toRotationMatrix();
    const double z_wobble = uniform(-0.003, 0.003);
    const Nominal n0 = cur;
    auto local = [=](double phi) {
      // Ellipse with semi-axes r*aspect, r along direction ell, in the (tilted) plane.
      const Eigen::Vector2d e(aspect * r * std::cos(phi - ell), r * std::sin(phi - ell));
      const Eigen::Vector2d xy(std::cos(ell) * e.x() - std::sin(ell) * e.y(), std::sin(ell) * e.x() + std::cos(ell) * e.y());
      return Eigen::Vector3d(plane * Eigen::Vector3d(xy.x(), xy.y(), 0.0));
    };
    const Eigen::Vector3d start = local(phi0);
    phase(duration, [=](double s) {
      Nominal n = n0;
      const double phi = phi0 + dir * 2.0 * kPi * turns * progress(prof, s, false, false);
      n.p = n0.p + local(phi) - start + Eigen::Vector3d(0, 0, z_wobble * bump(s));
      return n;
    }, GestureKind::Circle, true);
  }

  // ----- interface gestures (docs/gestures.md, "Gestures in place of buttons") -----
  // A nod of the tool axis about the TCP and back (point).
  void nod(Profile prof = Profile::MinJerk) {
    const double angle = uniform(30.0, 60.0) * kDeg;
    const double ret = uniform(-0.15, 0.15);
    const Eigen::Vector3d axis = horizontal_random();
    const double t_out = uniform(0.25, 0.6), dwell = uniform(0.0, 0.08), t_back = uniform(0.25, 0.6);
    const Eigen::Vector3d shake = uniform(0.0, 0.005) * unit_random();
    const double wobble = uniform(-4, 4) * kDeg;
    const Nominal n0 = cur;
    const double total = t_out + dwell + t_back;
    phase(total, [=](double s) {
      const double tt = s * total;
      Nominal n = n0;
      double e;
      if (tt <= t_out) e = progress(prof, tt / t_out, false, true);
      else if (tt <= t_out + dwell) e = 1.0;
      else e = 1.0 + (ret - 1.0) * progress(prof, (tt - t_out - dwell) / t_back, true, false);
      n.R_base = Eigen::AngleAxisd(e * angle, axis).toRotationMatrix() * n0.R_base;
      n.p = n0.p + bump(s) * shake;
      n.theta = n0.theta + wobble * bump(s);
      return n;
    }, GestureKind::Point, true);
  }

  // Two pins in one motion, down (tap twice) or up (lift twice), without a rest between them.
  void double_pin(bool down, Profile prof = Profile::MinJerk) {
    const double depth = uniform(0.012, 0.05);
    const double second = depth * uniform(0.75, 1.0);  // the second excursion a little smaller
    const double duration = uniform(0.8, 2.2);
    const Eigen::Vector3d side = uniform(0.0, 0.12) * depth * horizontal_random();
    const Eigen::Vector3d end = uniform(0.0, 0.15) * depth * unit_random();
    const double wobble = uniform(-2, 2) * kDeg;
    const double sign = down ? -1.0 : 1.0;
    const Nominal n0 = cur;
    phase(duration, [=](double s) {
      Nominal n = n0;
      const double u = progress(prof, s, false, false);
      const double a = u < 0.5 ? depth : second;
      n.p = n0.p + Eigen::Vector3d(0, 0, sign * a * 0.5 * (1.0 - std::cos(4.0 * kPi * u))) + bump(s) * side + min_jerk(s) * end;
      n.theta = n0.theta + wobble * bump(s);
      return n;
    }, down ? GestureKind::TapTwice : GestureKind::LiftTwice, true);
  }

  // The last joint back and forth through its start: three (sometimes four) lobes.
  void wiggle(Profile prof = Profile::MinJerk) {
    const double angle = (chance(0.5) ? 1.0 : -1.0) * uniform(15.0, 45.0) * kDeg;
    const int lobes = chance(0.8) ? 3 : 4;
    const double duration = uniform(0.9, 2.5) * lobes / 3.0;
    const Eigen::Vector3d shake = uniform(0.0, 0.003) * unit_random();
    const Eigen::Vector3d tilt_axis = horizontal_random();
    const double tilt = uniform(0.0, 3.0) * kDeg;
    const Nominal n0 = cur;
    phase(duration, [=](double s) {
      Nominal n = n0;
      n.theta = n0.theta + angle * std::sin(kPi * lobes * progress(prof, s, false, false));
      n.p = n0.p + bump(s) * shake;
      n.R_base = Eigen::AngleAxisd(tilt * bump(s), tilt_axis).toRotationMatrix() * n0.R_base;
      return n;
    }, GestureKind::Wiggle, true);
  }

  void any(GestureKind kind, const GestureOptions& o) {
    switch (kind) {
      case GestureKind::PinDown: pin(true, o.profile, o.edge); break;
      case GestureKind::PinUp: pin(false, o.profile, o.edge); break;
      case GestureKind::TwistCw: twist(true, o.profile, o.edge); break;
      case GestureKind::TwistCcw: twist(false, o.profile, o.edge); break;
      case GestureKind::Circle: circle(o.profile, o.edge); break;
      case GestureKind::Point: nod(o.profile); break;
      case GestureKind::LiftTwice: double_pin(false, o.profile); break;
      case GestureKind::TapTwice: double_pin(true, o.profile); break;
      case GestureKind::Wiggle: wiggle(o.profile); break;
      case GestureKind::Guiding: guiding_action(); break;
    }
  }

  // ----- ordinary guiding -----
  Eigen::Vector3d workspace_point() {
    return Eigen::Vector3d(uniform(0.3, 0.7), uniform(-0.6, 0.5), uniform(0.05, 0.5));
  }

  void reach(const Eigen::Vector3d& target, double mean_speed, double yaw_change, double tilt_change,
             Profile prof = Profile::MinJerk, bool abrupt_start = false) {
    const double d = (target - cur.p).norm();
    const double duration = std::max(0.5, d / mean_speed);
    const Nominal n0 = cur;
    const Eigen::Matrix3d R_tilt = Eigen::AngleAxisd(tilt_change, horizontal_random()).toRotationMatrix();
    const Eigen::AngleAxisd aa(R_tilt);
    phase(duration, [=](double s) {
      Nominal n = n0;
      const double m = progress(prof, s, !abrupt_start, abrupt_start);
      n.p = n0.p + m * (target - n0.p);
      n.theta = n0.theta + m * yaw_change;
      n.R_base = Eigen::AngleAxisd(m * aa.angle(), aa.axis()).toRotationMatrix() * n0.R_base;
      return n;
    }, GestureKind::Guiding, true);
  }

  Profile random_profile() {
    const double u = uniform(0, 1);
    return u < 0.6 ? Profile::MinJerk : (u < 0.8 ? Profile::Trapezoid : Profile::SineAbrupt);
  }

  void guiding_action() {
    const double u = uniform(0, 1);
    if (u < 0.4) {
      // One or more chained reaches between random points, with wrist changes; some end
      // abruptly (SineAbrupt: full speed at the end).
      const int chain = chance(0.5) ? 1 : 1 + static_cast<int>(uniform(1, 4));
      for (int i = 0; i < chain; ++i) {
        Eigen::Vector3d target = workspace_point();
        while ((target - cur.p).norm() < 0.05) target = workspace_point();
        reach(target, uniform(0.1, 0.35), uniform(-60, 60) * kDeg, uniform(0, 15) * kDeg, random_profile());
      }
    } else if (u < 0.5) {
      // Lift and place: a rise of 2-8 cm that runs straight into a descent (no pause at the
      // top) while carrying the tool 5-30 cm sideways; the descent ends up to 3 cm off the
      // start height.
      const Eigen::Vector3d carry = uniform(0.05, 0.3) * horizontal_random();
      const double h = uniform(0.02, 0.08);
      const Eigen::Vector3d target = cur.p + carry + Eigen::Vector3d(0, 0, uniform(-0.03, 0.03));
      const Eigen::Vector3d p0 = cur.p;
      const double lead = uniform(0.0, 0.5);  // share of the carry done while rising
      const double speed = uniform(0.1, 0.35);
      if (chance(0.5)) {
        // Two strokes: up (with part of the carry), then down; the speed is zero only at the top.
        const Profile prof = random_profile();
        const Eigen::Vector3d top = p0 + lead * carry + Eigen::Vector3d(0, 0, h + std::max(0.0, target.z() - p0.z()));
        reach(top, speed, uniform(-20, 20) * kDeg, uniform(0, 5) * kDeg, prof);
        reach(target, speed, uniform(-20, 20) * kDeg, uniform(0, 5) * kDeg, prof);
      } else {
        // One stroke: the height follows a parabola over the progress, the carry goes on.
        const double duration = std::max(0.6, (carry.norm() + 2 * h) / speed);
        const Nominal n0 = cur;
        const double top = h + std::max(0.0, target.z() - p0.z());
        phase(duration, [=](double s) {
          Nominal n = n0;
          const double m = min_jerk(s);
          n.p = p0 + m * (target - p0);
          n.p.z() += 4.0 * top * m * (1.0 - m);
          return n;
        }, GestureKind::Guiding, true);
      }
    } else if (u < 0.75) {
      // Small adjustment in any direction (also straight down or up), then a stop.
      const Eigen::Vector3d target = cur.p + uniform(0.005, 0.04) * unit_random();
      reach(target, uniform(0.02, 0.08), uniform(-5, 5) * kDeg, uniform(0, 3) * kDeg);
    } else if (u < 0.87) {
      // Align the wrist to an object: a one-way last-joint rotation.
      const double angle = (chance(0.5) ? 1 : -1) * uniform(10, 90) * kDeg;
      const Eigen::Vector3d target = cur.p + uniform(0.0, 0.01) * unit_random();
      reach(target, 0.02, angle, uniform(0, 3) * kDeg);
    } else {
      // Slow fine positioning: a wandering path at 10-30 mm/s.
      const double duration = uniform(1.0, 3.0);
      const Nominal n0 = cur;
      Eigen::Vector3d a[3], b[3];
      for (int i = 0; i < 3; ++i) {
        a[i] = uniform(0.003, 0.015) * unit_random();
        b[i] = uniform(0.003, 0.015) * unit_random();
      }
      const double w = uniform(0.3, 1.0);
      phase(duration, [=](double s) {
        Nominal n = n0;
        const double x = s * duration * w * 2 * kPi;
        Eigen::Vector3d d = Eigen::Vector3d::Zero();
        for (int i = 0; i < 3; ++i) d += a[i] * std::sin((i + 1) * x) + b[i] * (1.0 - std::cos((i + 1) * x));
        n.p = n0.p + d;
        return n;
      }, GestureKind::Guiding, true);
    }
    // Pause, or go on at once (hesitation-free continuation).
    if (chance(0.8)) hold(uniform(0.3, 3.0));
  }

  // Tremor and drift per trajectory, added to the nominal path.
  Trajectory finish() {
    Trajectory out;
    const double scale = cfg.tremor_scale;
    const double rms = uniform(cfg.tremor_rms_min_m, cfg.tremor_rms_max_m) * scale;
    constexpr int K = 5;
    double f[3][K], ph[3][K], fr[3][K], phr[3][K], fd[3][2], phd[3][2];
    for (int ax = 0; ax < 3; ++ax) {
      for (int k = 0; k < K; ++k) {
        f[ax][k] = uniform(cfg.tremor_f_min_hz, cfg.tremor_f_max_hz);
        ph[ax][k] = uniform(-kPi, kPi);
        fr[ax][k] = uniform(cfg.tremor_f_min_hz, cfg.tremor_f_max_hz);
        phr[ax][k] = uniform(-kPi, kPi);
      }
      for (int k = 0; k < 2; ++k) {
        fd[ax][k] = uniform(0.1, 0.5);
        phd[ax][k] = uniform(-kPi, kPi);
      }
    }
    const double amp = rms * std::sqrt(2.0 / K);
    const double amp_rot = cfg.tremor_rot_rms_rad * scale * std::sqrt(2.0 / K);
    const double amp_drift = cfg.drift_amplitude_m * scale * 0.5;
    out.samples.reserve(nominal.size());
    for (size_t i = 0; i < nominal.size(); ++i) {
      const double ts = times[i];
      Eigen::Vector3d noise = Eigen::Vector3d::Zero(), rot = Eigen::Vector3d::Zero();
      for (int ax = 0; ax < 3; ++ax) {
        for (int k = 0; k < K; ++k) {
          noise[ax] += amp * std::sin(2 * kPi * f[ax][k] * ts + ph[ax][k]);
          rot[ax] += amp_rot * std::sin(2 * kPi * fr[ax][k] * ts + phr[ax][k]);
        }
        for (int k = 0; k < 2; ++k) noise[ax] += amp_drift * std::sin(2 * kPi * fd[ax][k] * ts + phd[ax][k]);
      }
      const Nominal& n = nominal[i];
      MotionSample s;
      s.t = ts;
      s.X_world_tcp.setIdentity();
      const Eigen::Matrix3d R_noise = rot.norm() > 0 ? Eigen::AngleAxisd(rot.norm(), rot.normalized()).toRotationMatrix()
                                                     : Eigen::Matrix3d::Identity();
      s.X_world_tcp.linear() = R_noise * n.R_base * rot_z(n.theta);
      s.X_world_tcp.translation() = n.p + noise;
      s.q_last = q_offset + n.theta;
      out.samples.push_back(s);
    }
    out.labels = labels;
    return out;
  }
};

GestureGenerator::GestureGenerator(std::uint64_t seed, GeneratorConfig config) : config_(config), rng_(seed) {}

Trajectory GestureGenerator::gesture(GestureKind kind) {
  Impl g{config_, rng_, {}, {}, {}, {}, 0.0, 0.0};
  g.start_random_pose();
  g.standstill();
  g.any(kind, GestureOptions{});
  g.standstill();
  return g.finish();
}

Trajectory GestureGenerator::gesture(GestureKind kind, const GestureOptions& o) {
  Impl g{config_, rng_, {}, {}, {}, {}, 0.0, 0.0};
  g.start_random_pose();
  g.standstill();
  g.any(kind, o);
  if (o.rest_after_s >= 0) {
    g.hold(o.rest_after_s);
    Eigen::Vector3d target = g.workspace_point();
    while ((target - g.cur.p).norm() < 0.05) target = g.workspace_point();
    g.reach(target, g.uniform(0.1, 0.35), g.uniform(-30, 30) * kDeg, g.uniform(0, 10) * kDeg, o.profile, true);
  }
  g.standstill();
  return g.finish();
}

Trajectory GestureGenerator::guiding(double duration_s) {
  Impl g{config_, rng_, {}, {}, {}, {}, 0.0, 0.0};
  g.start_random_pose();
  g.standstill();
  while (g.t < duration_s) g.guiding_action();
  g.standstill();
  return g.finish();
}

Trajectory GestureGenerator::session(int gestures, double guiding_between_s) {
  Impl g{config_, rng_, {}, {}, {}, {}, 0.0, 0.0};
  g.start_random_pose();
  g.standstill();
  for (int i = 0; i < gestures; ++i) {
    const double t_guiding_end = g.t + guiding_between_s;
    while (g.t < t_guiding_end) g.guiding_action();
    g.standstill();
    const int k = 1 + static_cast<int>(g.uniform(0, 5 - 1e-9));
    switch (static_cast<GestureKind>(k)) {
      case GestureKind::PinDown: g.pin(true); break;
      case GestureKind::PinUp: g.pin(false); break;
      case GestureKind::TwistCw: g.twist(true); break;
      case GestureKind::TwistCcw: g.twist(false); break;
      default: g.circle(); break;
    }
    g.standstill();
  }
  return g.finish();
}

GestureKind predicted_kind(const std::vector<GestureEvent>& events) {
  int n = 0;
  GestureKind k = GestureKind::Guiding;
  for (const GestureEvent& e : events) {
    if (e.verdict == SegmentVerdict::Gesture) {
      ++n;
      k = e.kind;
    }
  }
  return n == 1 ? k : GestureKind::Guiding;
}

}  // namespace ersa::testing
