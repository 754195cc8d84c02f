// The classification of one motion segment: its features, then every enabled gesture's criteria
// (docs/gestures.md); the gesture that passes with the largest margin, else the nearest miss.
#include <algorithm>
#include <cmath>
#include <vector>

#include "ersa/recognizer.hpp"
#include "ersa/recognizer_criteria.hpp"

namespace ersa {

using namespace recognizer_detail;

namespace {

using PathPoint = GestureRecognizer::PathPoint;

// Excursions with hysteresis: below the start (dips) and above it (humps), each counted when it
// passes out_ratio of the largest after the path came back within in_ratio of it; and last-joint
// lobes past wiggle_min_angle_rad on alternating sides of the start.
void count_excursions(const PathPoint* pts, int n, double z0, double q0, const RecognizerConfig& c, GestureFeatures& f) {
  // Excursions too small to be almost a pin are not counted (tremor about a flat path).
  auto count = [&](double largest, auto&& offset) {
    if (largest < c.near_min_factor * c.pin_min_depth_m) return 0;
    int k = 0;
    bool in = true;
    for (int i = 0; i < n; ++i) {
      const double d = offset(pts[i]);
      if (in && d >= c.double_pin_out_ratio * largest) ++k, in = false;
      else if (!in && d <= c.double_pin_in_ratio * largest) in = true;
    }
    return k;
  };
  f.dips = count(f.depth_m, [&](const PathPoint& p) { return z0 - p.p.z(); });
  f.humps = count(f.height_m, [&](const PathPoint& p) { return p.p.z() - z0; });
  int side = 0;
  f.twist_lobes = 0;
  for (int i = 0; i < n; ++i) {
    const double dq = c.twist_sign * (pts[i].q_last - q0);
    if (dq >= c.wiggle_min_angle_rad && side != 1) ++f.twist_lobes, side = 1;
    else if (dq <= -c.wiggle_min_angle_rad && side != -1) ++f.twist_lobes, side = -1;
  }
}

// The interface gestures in use, after the paper's five.
void add_interface_candidates(const RecognizerConfig& c, GestureSet gestures, const GestureFeatures& f, double twist_max_abs,
                              std::vector<Candidate>& out) {
  if (gestures.has(GestureKind::Point)) {
    out.push_back({GestureKind::Point, evaluate({
        {"tilt", f.tilt_rad, c.point_min_tilt_rad, true, Unit::Radian},
        {"tilt", f.tilt_rad, c.point_max_tilt_rad, false, Unit::Radian},
        {"duration", f.duration_s, c.point_min_duration_s, true, Unit::Second},
        {"duration", f.duration_s, c.point_max_duration_s, false, Unit::Second},
        {"return ratio (end tilt/tilt)", ratio(f.tilt_return_rad, f.tilt_rad), c.point_max_return_ratio, false, Unit::Ratio},
        {"TCP translation", f.translation_m, c.point_max_translation_m, false, Unit::Metre},
    }, c)});
  }
  // Two pins in one motion: the pin's limits on depth, drift and tilt, the pair's duration.
  auto twice = [&](GestureKind kind, double amplitude, double overshoot, int count, const char* amp_name, const char* count_name) {
    Candidate k{kind, evaluate({
        {amp_name, amplitude, c.pin_min_depth_m, true, Unit::Metre},
        {amp_name, amplitude, c.pin_max_depth_m, false, Unit::Metre},
        {count_name, double(count), 2, true, Unit::Count},
        {count_name, double(count), 2, false, Unit::Count},
        {"duration", f.duration_s, c.double_pin_min_duration_s, true, Unit::Second},
        {"duration", f.duration_s, c.double_pin_max_duration_s, false, Unit::Second},
        {"lateral/vertical ratio", ratio(f.lateral_m, amplitude), c.pin_max_lateral_ratio, false, Unit::Ratio},
        {"overshoot ratio", ratio(overshoot, amplitude), c.pin_max_overshoot_ratio, false, Unit::Ratio},
        {"return ratio (end offset/amplitude)", ratio(f.net_displacement_m, amplitude), c.pin_max_return_ratio, false, Unit::Ratio},
        {"last-joint rotation", twist_max_abs, c.pin_max_twist_rad, false, Unit::Radian},
        {"tilt", f.tilt_rad, c.pin_max_tilt_rad, false, Unit::Radian},
    }, c)};
    // One excursion is a pin, not almost a pair: its near miss stays the pin's.
    if (count < 2) k.eval.near = false;
    out.push_back(k);
  };
  if (gestures.has(GestureKind::LiftTwice)) twice(GestureKind::LiftTwice, f.height_m, f.depth_m, f.humps, "height", "lifts");
  if (gestures.has(GestureKind::TapTwice)) twice(GestureKind::TapTwice, f.depth_m, f.height_m, f.dips, "depth", "dips");
  if (gestures.has(GestureKind::Wiggle)) {
    Candidate k{GestureKind::Wiggle, evaluate({
        {"lobes", double(f.twist_lobes), double(c.wiggle_min_lobes), true, Unit::Count},
        {"last-joint excursion", twist_max_abs, c.wiggle_max_angle_rad, false, Unit::Radian},
        {"duration", f.duration_s, c.wiggle_min_duration_s, true, Unit::Second},
        {"duration", f.duration_s, c.wiggle_max_duration_s, false, Unit::Second},
        {"end angle", f.twist_return_rad, c.wiggle_max_return_rad, false, Unit::Radian},
        {"TCP translation", f.translation_m, c.twist_max_translation_m, false, Unit::Metre},
        {"tilt", f.tilt_rad, c.twist_max_tilt_rad, false, Unit::Radian},
    }, c)};
    // A twist goes one way: it is not almost a wiggle.
    if (f.twist_lobes < 2) k.eval.near = false;
    out.push_back(k);
  }
}

}  // namespace

GestureEvent GestureRecognizer::classify(double t_end, double t_detected, int first, int n_end, const PoseMean& before,
                                         double t_start) const {
  const PathPoint* pts = segment_.data() + first;
  const int n = n_end - first;
  const RecognizerConfig& c = config_;
  GestureEvent e;
  e.t_start = t_start;
  e.t_end = t_end;
  e.t_detected = t_detected;
  e.X_world_tcp_before = before.pose();
  e.q_last_before = before.q_last;
  e.X_world_tcp_after = after_.pose();

  GestureFeatures& f = e.features;
  const Eigen::Vector3d p0 = before.p;
  const Eigen::Vector3d z0 = e.X_world_tcp_before.linear().col(2);
  const double q0 = before.q_last;
  const Eigen::Vector3d p1 = after_.p;
  f.duration_s = t_end - t_start;
  f.path_points = n;
  f.truncated = truncated_;
  f.net_displacement_m = (p1 - p0).norm();
  f.circle_closure_m = (p1 - p0).head<2>().norm();
  f.twist_return_rad = std::abs(after_.q_last - q0);

  double z_min = p0.z(), z_max = p0.z(), twist_pos = 0, twist_neg = 0;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (int i = 0; i < n; ++i) {
    const PathPoint& pt = pts[i];
    const Eigen::Vector3d d = pt.p - p0;
    z_min = std::min(z_min, pt.p.z());
    z_max = std::max(z_max, pt.p.z());
    f.lateral_m = std::max(f.lateral_m, d.head<2>().norm());
    f.translation_m = std::max(f.translation_m, d.norm());
    f.tilt_rad = std::max(f.tilt_rad, std::acos(std::clamp(pt.z_axis.dot(z0), -1.0, 1.0)));
    const double dq = c.twist_sign * (pt.q_last - q0);
    twist_pos = std::max(twist_pos, dq);
    twist_neg = std::max(twist_neg, -dq);
    centroid += pt.p.head<2>();
  }
  f.depth_m = p0.z() - z_min;
  f.height_m = z_max - p0.z();
  f.vertical_extent_m = z_max - z_min;
  f.twist_rad = twist_pos >= twist_neg ? twist_pos : -twist_neg;
  f.twist_opposite_rad = twist_pos >= twist_neg ? twist_neg : twist_pos;
  f.tilt_return_rad = std::acos(std::clamp(e.X_world_tcp_after.linear().col(2).dot(z0), -1.0, 1.0));
  count_excursions(pts, n, p0.z(), q0, c, f);

  // Horizontal circle: algebraic (Kasa) least-squares fit about the centroid, then the
  // geometric RMS residual and the angle swept about the centre.
  if (n >= 3) {
    centroid /= n;
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d u = pts[i].p.head<2>() - centroid;
      const Eigen::Vector3d row(u.x(), u.y(), 1.0);
      A += row * row.transpose();
      b += row * u.squaredNorm();
    }
    const Eigen::Vector3d sol = A.ldlt().solve(b);
    const Eigen::Vector2d center_local(sol.x() / 2, sol.y() / 2);
    const double r2 = sol.z() + center_local.squaredNorm();
    if (sol.allFinite() && r2 > 0) {
      const double r = std::sqrt(r2);
      const Eigen::Vector2d center = centroid + center_local;
      double ss = 0, swept = 0, prev_angle = 0;
      for (int i = 0; i < n; ++i) {
        const Eigen::Vector2d u = pts[i].p.head<2>() - center;
        ss += (u.norm() - r) * (u.norm() - r);
        const double angle = std::atan2(u.y(), u.x());
        if (i > 0) {
          double d = angle - prev_angle;
          d -= 2 * kPi * std::round(d / (2 * kPi));
          swept += d;
        }
        prev_angle = angle;
      }
      f.circle_radius_m = r;
      f.circle_center_world = Eigen::Vector3d(center.x(), center.y(), 0.5 * (z_min + z_max));
      f.circle_fit_rms_m = std::sqrt(ss / n);
      f.circle_coverage_rad = swept;
    }
  }

  if (truncated_) {
    e.verdict = SegmentVerdict::Guiding;
    e.kind = GestureKind::Guiding;
    e.reason = "motion longer than the " + format_value(c.max_segment_duration_s, Unit::Second) + " cap: plain guiding";
    return e;
  }

  const double twist_max_abs = std::max(twist_pos, twist_neg);
  const double r = f.circle_radius_m;
  auto pin = [&](double amplitude, double overshoot, const char* amp_name) {
    return std::vector<Criterion>{
        {amp_name, amplitude, c.pin_min_depth_m, true, Unit::Metre},
        {amp_name, amplitude, c.pin_max_depth_m, false, Unit::Metre},
        {"duration", f.duration_s, c.pin_min_duration_s, true, Unit::Second},
        {"duration", f.duration_s, c.pin_max_duration_s, false, Unit::Second},
        {"lateral/vertical ratio", ratio(f.lateral_m, amplitude), c.pin_max_lateral_ratio, false, Unit::Ratio},
        {"overshoot ratio", ratio(overshoot, amplitude), c.pin_max_overshoot_ratio, false, Unit::Ratio},
        {"return ratio (end offset/amplitude)", ratio(f.net_displacement_m, amplitude), c.pin_max_return_ratio, false, Unit::Ratio},
        {"last-joint rotation", twist_max_abs, c.pin_max_twist_rad, false, Unit::Radian},
        {"tilt", f.tilt_rad, c.pin_max_tilt_rad, false, Unit::Radian},
    };
  };
  auto twist = [&](double angle, double opposite) {
    return std::vector<Criterion>{
        {"twist angle", angle, c.twist_min_angle_rad, true, Unit::Radian},
        {"twist angle", angle, c.twist_max_angle_rad, false, Unit::Radian},
        {"duration", f.duration_s, c.twist_min_duration_s, true, Unit::Second},
        {"duration", f.duration_s, c.twist_max_duration_s, false, Unit::Second},
        {"return ratio (end angle/twist angle)", ratio(f.twist_return_rad, angle), c.twist_max_return_ratio, false, Unit::Ratio},
        {"opposite-rotation ratio", ratio(opposite, angle), c.twist_max_opposite_ratio, false, Unit::Ratio},
        {"TCP translation", f.translation_m, c.twist_max_translation_m, false, Unit::Metre},
        {"tilt", f.tilt_rad, c.twist_max_tilt_rad, false, Unit::Radian},
    };
  };
  const std::vector<Criterion> circle = {
      {"radius", r, c.circle_min_radius_m, true, Unit::Metre},
      {"radius", r, c.circle_max_radius_m, false, Unit::Metre},
      {"swept angle", std::abs(f.circle_coverage_rad), c.circle_min_coverage_rad, true, Unit::Radian},
      {"swept angle", std::abs(f.circle_coverage_rad), c.circle_max_coverage_rad, false, Unit::Radian},
      {"duration", f.duration_s, c.circle_min_duration_s, true, Unit::Second},
      {"duration", f.duration_s, c.circle_max_duration_s, false, Unit::Second},
      {"closure gap/radius", ratio(f.circle_closure_m, r), c.circle_max_closure_ratio, false, Unit::Ratio},
      {"fit RMS/radius", ratio(f.circle_fit_rms_m, r), c.circle_max_fit_rms_ratio, false, Unit::Ratio},
      {"vertical extent/radius", ratio(f.vertical_extent_m, r), c.circle_max_vertical_ratio, false, Unit::Ratio},
  };

  // With tapping (lifting) twice in use a pin is one excursion, else it is any number of them.
  std::vector<Criterion> pin_down = pin(f.depth_m, f.height_m, "depth"), pin_up = pin(f.height_m, f.depth_m, "height");
  if (gestures_.has(GestureKind::TapTwice)) pin_down.push_back({"dips", double(f.dips), 1, false, Unit::Count});
  if (gestures_.has(GestureKind::LiftTwice)) pin_up.push_back({"lifts", double(f.humps), 1, false, Unit::Count});
  std::vector<Candidate> candidates = {
      {GestureKind::PinDown, evaluate(pin_down, c)},
      {GestureKind::PinUp, evaluate(pin_up, c)},
      {GestureKind::TwistCw, evaluate(twist(twist_pos, twist_neg), c)},
      {GestureKind::TwistCcw, evaluate(twist(twist_neg, twist_pos), c)},
      {GestureKind::Circle, evaluate(circle, c)},
  };
  add_interface_candidates(c, gestures_, f, twist_max_abs, candidates);
  const Candidate* best_pass = nullptr;
  const Candidate* best_near = nullptr;
  for (const Candidate& k : candidates) {
    if (k.eval.pass && (!best_pass || k.eval.confidence > best_pass->eval.confidence)) best_pass = &k;
    if (!k.eval.pass && k.eval.near && (!best_near || k.eval.confidence > best_near->eval.confidence)) best_near = &k;
  }
  if (best_pass) {
    e.verdict = SegmentVerdict::Gesture;
    e.kind = best_pass->kind;
    e.confidence = best_pass->eval.confidence;
  } else if (best_near) {
    e.verdict = SegmentVerdict::Rejected;
    e.kind = best_near->kind;
    e.confidence = best_near->eval.confidence;
    e.reason = std::string(to_string(best_near->kind)) + " rejected: " + best_near->eval.failures;
  } else {
    e.verdict = SegmentVerdict::Guiding;
    e.kind = GestureKind::Guiding;
  }
  return e;
}

}  // namespace ersa
