#include "ersa/recognizer.hpp"
#include "ersa/fields_json.hpp"
#include "ersa/recognizer_criteria.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace ersa {

using namespace recognizer_detail;

namespace {

constexpr double kMaxSmoothingRateHz = 1000.0;  // path smoothing keeps every sample up to this rate

Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

bool finite_pose(const Eigen::Isometry3d& X) { return X.matrix().allFinite(); }

}  // namespace

std::string_view to_string(GestureKind k) {
  switch (k) {
    case GestureKind::Guiding: return "guiding";
    case GestureKind::PinDown: return "pin_down";
    case GestureKind::PinUp: return "pin_up";
    case GestureKind::TwistCw: return "twist_cw";
    case GestureKind::TwistCcw: return "twist_ccw";
    case GestureKind::Circle: return "circle";
    case GestureKind::Point: return "point";
    case GestureKind::LiftTwice: return "lift_twice";
    case GestureKind::TapTwice: return "tap_twice";
    case GestureKind::Wiggle: return "wiggle";
  }
  return "guiding";
}

bool is_interface_gesture(GestureKind k) {
  return k == GestureKind::Point || k == GestureKind::LiftTwice || k == GestureKind::TapTwice || k == GestureKind::Wiggle;
}

GestureSet GestureSet::classic() {
  GestureSet g;
  for (GestureKind k : {GestureKind::PinDown, GestureKind::PinUp, GestureKind::TwistCw, GestureKind::TwistCcw, GestureKind::Circle})
    g.add(k);
  return g;
}

GestureSet GestureSet::all() {
  GestureSet g = classic();
  for (int i = 0; i < kGestureKindCount; ++i)
    if (is_interface_gesture(static_cast<GestureKind>(i))) g.add(static_cast<GestureKind>(i));
  return g;
}

std::optional<GestureKind> gesture_kind_from_string(std::string_view s) {
  for (int i = 0; i < kGestureKindCount; ++i) {
    if (to_string(static_cast<GestureKind>(i)) == s) return static_cast<GestureKind>(i);
  }
  return std::nullopt;
}

std::string_view to_string(SegmentVerdict v) {
  switch (v) {
    case SegmentVerdict::Gesture: return "gesture";
    case SegmentVerdict::Rejected: return "rejected";
    case SegmentVerdict::Guiding: return "guiding";
  }
  return "guiding";
}

Expected<RecognizerConfig> validated(const RecognizerConfig& c) {
  if (auto [field, problem] = fields::first_range_problem(c); !problem.empty())
    return make_error("recognizer config: " + field + " " + problem);
  auto bad = [](const std::string& m) { return make_error("recognizer config: " + m); };
  if (c.velocity_filter_tau_s < 0) return bad("velocity_filter_tau_s must be >= 0");
  if (c.standstill_enter_speed_mps <= 0 || c.standstill_enter_rate_radps <= 0) return bad("standstill enter thresholds must be positive");
  if (c.standstill_leave_speed_mps < c.standstill_enter_speed_mps) return bad("standstill_leave_speed_mps must be >= standstill_enter_speed_mps (hysteresis)");
  if (c.standstill_leave_rate_radps < c.standstill_enter_rate_radps) return bad("standstill_leave_rate_radps must be >= standstill_enter_rate_radps (hysteresis)");
  if (c.standstill_min_duration_s <= 0) return bad("standstill_min_duration_s must be positive");
  if (c.standstill_pose_window_s <= 0) return bad("standstill_pose_window_s must be positive");
  if (c.buffer_period_s <= 0) return bad("buffer_period_s must be positive");

  if (c.preroll_s < 0) return bad("preroll_s must be >= 0");
  if (c.max_segment_duration_s <= 0) return bad("max_segment_duration_s must be positive");
  if (c.max_segment_duration_s / c.buffer_period_s > 1e6) return bad("max_segment_duration_s / buffer_period_s exceeds 1e6 points");
  if (c.pin_min_duration_s > c.pin_max_duration_s) return bad("pin_min_duration_s > pin_max_duration_s");
  if (c.pin_min_depth_m <= 0 || c.pin_min_depth_m > c.pin_max_depth_m) return bad("need 0 < pin_min_depth_m <= pin_max_depth_m");
  if (c.twist_min_duration_s > c.twist_max_duration_s) return bad("twist_min_duration_s > twist_max_duration_s");
  if (c.twist_min_angle_rad <= 0 || c.twist_min_angle_rad > c.twist_max_angle_rad) return bad("need 0 < twist_min_angle_rad <= twist_max_angle_rad");
  if (c.twist_sign != 1.0 && c.twist_sign != -1.0) return bad("twist_sign must be +1 or -1");
  if (c.circle_min_duration_s > c.circle_max_duration_s) return bad("circle_min_duration_s > circle_max_duration_s");
  if (c.circle_min_radius_m <= 0 || c.circle_min_radius_m > c.circle_max_radius_m) return bad("need 0 < circle_min_radius_m <= circle_max_radius_m");
  if (c.circle_min_coverage_rad <= 0 || c.circle_min_coverage_rad > c.circle_max_coverage_rad) return bad("need 0 < circle_min_coverage_rad <= circle_max_coverage_rad");
  if (c.point_min_duration_s > c.point_max_duration_s) return bad("point_min_duration_s > point_max_duration_s");
  if (c.point_min_tilt_rad > c.point_max_tilt_rad) return bad("point_min_tilt_rad > point_max_tilt_rad");
  if (c.double_pin_min_duration_s > c.double_pin_max_duration_s) return bad("double_pin_min_duration_s > double_pin_max_duration_s");
  if (c.double_pin_in_ratio >= c.double_pin_out_ratio) return bad("double_pin_in_ratio must be < double_pin_out_ratio (hysteresis)");
  if (c.wiggle_min_duration_s > c.wiggle_max_duration_s) return bad("wiggle_min_duration_s > wiggle_max_duration_s");
  if (c.wiggle_min_angle_rad > c.wiggle_max_angle_rad) return bad("wiggle_min_angle_rad > wiggle_max_angle_rad");
  if (c.near_min_factor <= 0 || c.near_min_factor > 1) return bad("near_min_factor must be in (0, 1]");
  if (c.near_max_factor < 1) return bad("near_max_factor must be >= 1");
  return c;
}

Expected<RecognizerConfig> recognizer_config_from_json(const nlohmann::json& j, RecognizerConfig base) {
  try {
    return validated(fields::JsonReader::read(j, base));
  } catch (const fields::JsonFieldError& e) {
    std::string m = e.what();
    if (m.rfind("$.", 0) == 0) m = m.substr(2);
    // "$.pin_depth: unknown key" -> recognizer config: unknown parameter "pin_depth"
    if (auto k = m.find(": unknown key"); k != std::string::npos) return make_error("recognizer config: unknown parameter \"" + m.substr(0, k) + "\"");
    return make_error("recognizer config: " + m);
  }
}

nlohmann::json to_json(const RecognizerConfig& c) { return fields::JsonWriter::write(c); }

nlohmann::json to_json(const GestureEvent& e) {
  auto vec = [](const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); };
  auto pose = [&](const Eigen::Isometry3d& X) {
    const Eigen::Quaterniond q(X.rotation());
    return nlohmann::json{{"p", vec(X.translation())}, {"q_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
  };
  const GestureFeatures& f = e.features;
  nlohmann::json j;
  j["kind"] = std::string(to_string(e.kind));
  j["verdict"] = std::string(to_string(e.verdict));
  j["t_start"] = e.t_start;
  j["t_end"] = e.t_end;
  j["t_detected"] = e.t_detected;
  j["confidence"] = e.confidence;
  if (!e.reason.empty()) j["reason"] = e.reason;
  j["pose_before"] = pose(e.X_world_tcp_before);
  j["q_last_before"] = e.q_last_before;
  j["features"] = {{"duration_s", f.duration_s},
                   {"depth_m", f.depth_m},
                   {"height_m", f.height_m},
                   {"lateral_m", f.lateral_m},
                   {"translation_m", f.translation_m},
                   {"net_displacement_m", f.net_displacement_m},
                   {"tilt_rad", f.tilt_rad},
                   {"twist_rad", f.twist_rad},
                   {"twist_opposite_rad", f.twist_opposite_rad},
                   {"twist_return_rad", f.twist_return_rad},
                   {"circle_radius_m", f.circle_radius_m},
                   {"circle_center_world", vec(f.circle_center_world)},
                   {"circle_coverage_rad", f.circle_coverage_rad},
                   {"circle_fit_rms_m", f.circle_fit_rms_m},
                   {"circle_closure_m", f.circle_closure_m},
                   {"vertical_extent_m", f.vertical_extent_m},
                   {"tilt_return_rad", f.tilt_return_rad},
                   {"dips", f.dips},
                   {"humps", f.humps},
                   {"twist_lobes", f.twist_lobes},
                   {"path_points", f.path_points},
                   {"truncated", f.truncated}};
  return j;
}

// ---------------------------------------------------------------------------------------------

void GestureRecognizer::PoseMean::add(const MotionSample& s, double dt, double window) {
  const Eigen::Quaterniond qs(s.X_world_tcp.rotation());
  if (n == 0) {
    t_first = s.t;
    p = s.X_world_tcp.translation();
    q = qs;
    q_last = s.q_last;
    n = 1;
    return;
  }
  // Plain mean until the window is full, then exponential: O(1) and follows slow drift.
  const double alpha = std::max(1.0 / (n + 1), dt / window);
  p += alpha * (s.X_world_tcp.translation() - p);
  Eigen::Vector4d c = qs.coeffs();
  if (c.dot(q.coeffs()) < 0) c = -c;
  q.coeffs() = (1.0 - alpha) * q.coeffs() + alpha * c;
  q.normalize();
  q_last += alpha * (s.q_last - q_last);
  ++n;
}

Eigen::Isometry3d GestureRecognizer::PoseMean::pose() const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = q.toRotationMatrix();
  X.translation() = p;
  return X;
}

GestureRecognizer::GestureRecognizer(const RecognizerConfig& config, GestureSet gestures) : gestures_(gestures) {
  auto c = validated(config);
  if (!c) throw std::invalid_argument(c.error().message);
  config_ = *c;
  preroll_.resize(static_cast<size_t>(std::ceil(config_.preroll_s / config_.buffer_period_s)) + 2);
  // Twice the longest segment: a merged pair of motions (merge_max_pause_s) fits.
  segment_.resize(2 * (static_cast<size_t>(std::ceil(config_.max_segment_duration_s / config_.buffer_period_s)) +
                       preroll_.size() + 4));
  // Every sample of the smoothing window up to kMaxSmoothingRateHz (faster streams are thinned).
  smooth_.resize(static_cast<size_t>(std::ceil(config_.end_rest_smoothing_s * kMaxSmoothingRateHz)) + 2);
  reset();
}

void GestureRecognizer::reset() {
  state_ = State::Unknown;
  has_prev_ = false;
  v1_.setZero();
  v2_.setZero();
  w1_.setZero();
  w2_.setZero();
  speed_ = rate_ = 0;
  quiet_run_ = false;
  standstill_.reset();
  after_.reset();
  before_.reset();
  preroll_head_ = preroll_size_ = 0;
  segment_size_ = 0;
  last_store_t_ = -1e300;
  truncated_ = false;
  smooth_head_ = smooth_size_ = 0;
  last_smooth_t_ = -1e300;
  rest_n_ = 0;
  rest_.reset();
  exc_p_ = exc_q_ = exc_tilt_ = 0;
  merge_pending_ = merging_ = false;
  merge_n_ = merge_first_ = 0;
  mexc_p_ = mexc_q_ = mexc_tilt_ = 0;
  stir_ = {};
}

namespace {
double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0));
}
}  // namespace

bool GestureRecognizer::is_home(const Eigen::Vector3d& p, double q, const Eigen::Vector3d& z, const PoseMean& ref, double exc_p,
                                double exc_q, double exc_tilt) const {
  // Back where the motion started (a gesture returns; the turning point of a pin or twist is
  // its largest excursion, so it never counts as home). That holds in the motion's dominant
  // dimension (position for a pin or a circle, the last joint for a twist; excursions measured
  // in units of the smallest pin and twist); in the others the offset may also be what the
  // gestures tolerate there (a hand's grip turns a little while circling: 9 deg was seen),
  // else such a circle is not over before the hand has rested 0.3 s and is merged with the
  // next reach.
  const RecognizerConfig& c = config_;
  const double ratio = c.end_home_ratio;
  const bool position_dominant = exc_p / c.pin_min_depth_m >= exc_q / c.twist_min_angle_rad;
  const double p_limit = std::max(ratio * exc_p, 2.0 * c.end_rest_radius_m);
  const double q_limit = std::max(ratio * exc_q, 2.0 * c.end_rest_angle_rad);
  const double tilt_limit = std::max({ratio * exc_tilt, 2.0 * c.end_rest_angle_rad, c.twist_max_tilt_rad});
  return (p - ref.p).norm() <= (position_dominant ? p_limit : std::max(p_limit, c.twist_max_translation_m)) &&
         std::abs(q - ref.q_last) <= (position_dominant ? std::max(q_limit, c.pin_max_twist_rad) : q_limit) &&
         angle_between(z, ref.q.toRotationMatrix().col(2)) <= tilt_limit;
}

GestureEvent GestureRecognizer::end_motion(double t_end, double t_detected, int n) {
  GestureEvent own = classify(t_end, t_detected, merge_first_, n, before_, segment_t_start_);
  if (merging_ && own.verdict != SegmentVerdict::Gesture) {
    GestureEvent merged = classify(t_end, t_detected, 0, n, merge_before_, merge_t_start_);
    if (merged.verdict == SegmentVerdict::Gesture) return merged;
  }
  return own;
}

bool GestureRecognizer::track_rest(const MotionSample& s) {
  const RecognizerConfig& c = config_;
  const double dt = s.t - prev_.t;
  if (rest_n_ > 0) rest_.add(s, dt, 1e300);  // plain mean of the rest's samples
  // Moving average over the last end_rest_smoothing_s of samples (tremor is 8-12 Hz: a 0.1 s
  // window cancels 10 Hz and leaves about a quarter at 8 and 12 Hz). Every sample counts, so
  // the result does not depend on where a decimation grid happens to fall (a replay of a log
  // that starts elsewhere finds the same rests). Faster than the ring's rate: samples skipped.
  const int cap = static_cast<int>(smooth_.size());
  const double min_spacing = c.end_rest_smoothing_s / (cap - 2);
  if (smooth_size_ == 0 || s.t - last_smooth_t_ >= min_spacing * (1.0 - 1e-9)) {
    last_smooth_t_ = s.t;
    if (smooth_size_ == cap) {
      smooth_head_ = (smooth_head_ + 1) % cap;
      --smooth_size_;
    }
    smooth_[(smooth_head_ + smooth_size_) % cap] = PathPoint{s.t, s.X_world_tcp.translation(), s.X_world_tcp.linear().col(2), s.q_last};
    ++smooth_size_;
  }
  // Keep the samples of the window (the boundary half a sample inside: robust to rounded times).
  while (smooth_size_ > 1 && smooth_[smooth_head_].t <= s.t - c.end_rest_smoothing_s + 0.5 * dt) {
    smooth_head_ = (smooth_head_ + 1) % cap;
    --smooth_size_;
  }
  if (state_ != State::Motion) return false;
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), z = Eigen::Vector3d::Zero();
  double q = 0;
  for (int i = 0; i < smooth_size_; ++i) {
    const PathPoint& pt = smooth_[(smooth_head_ + i) % cap];
    p += pt.p;
    z += pt.z_axis;
    q += pt.q_last;
  }
  p /= smooth_size_;
  q /= smooth_size_;
  z.normalize();

  auto angle = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return angle_between(a, b); };
  exc_p_ = std::max(exc_p_, (p - before_.p).norm());
  exc_q_ = std::max(exc_q_, std::abs(q - before_.q_last));
  exc_tilt_ = std::max(exc_tilt_, angle(z, before_.q.toRotationMatrix().col(2)));
  if (merging_) {
    mexc_p_ = std::max(mexc_p_, (p - merge_before_.p).norm());
    mexc_q_ = std::max(mexc_q_, std::abs(q - merge_before_.q_last));
    mexc_tilt_ = std::max(mexc_tilt_, angle(z, merge_before_.q.toRotationMatrix().col(2)));
  }

  const bool inside = rest_n_ > 0 && (p - rest_p_).norm() <= c.end_rest_radius_m && std::abs(q - rest_q_) <= c.end_rest_angle_rad &&
                      angle(z, rest_z_.normalized()) <= c.end_rest_angle_rad;
  if (!inside) {
    rest_n_ = 1;
    rest_t0_ = s.t;
    rest_points_ = segment_size_;
    rest_p_ = p;
    rest_q_ = q;
    rest_z_ = z;
    rest_.reset();
    rest_.add(s, 0.0, 1e300);
    return false;
  }
  ++rest_n_;
  rest_p_ += (p - rest_p_) / rest_n_;
  rest_q_ += (q - rest_q_) / rest_n_;
  rest_z_ += (z - rest_z_) / rest_n_;
  if (s.t - rest_t0_ < c.end_rest_duration_s * (1.0 - 1e-9)) return false;
  return is_home(rest_p_, rest_q_, rest_z_, before_, exc_p_, exc_q_, exc_tilt_) ||
         (merging_ && is_home(rest_p_, rest_q_, rest_z_, merge_before_, mexc_p_, mexc_q_, mexc_tilt_));
}

void GestureRecognizer::enter_standstill(const MotionSample& s, const PoseMean& after) {
  state_ = State::Standstill;
  stir_ = {};
  standstill_ = after;
  last_quiet_t_ = s.t;
  preroll_head_ = preroll_size_ = 0;
  rest_n_ = 0;
  store_point(s, true);
}

void GestureRecognizer::store_point(const MotionSample& s, bool force) {
  if (!force && s.t - last_store_t_ < config_.buffer_period_s * (1.0 - 1e-9)) return;
  last_store_t_ = s.t;
  PathPoint pt{s.t, s.X_world_tcp.translation(), s.X_world_tcp.linear().col(2), s.q_last};
  if (state_ == State::Motion) {
    if (segment_size_ < static_cast<int>(segment_.size())) segment_[segment_size_++] = pt;
    else truncated_ = true;
  } else {
    const int cap = static_cast<int>(preroll_.size());
    preroll_[(preroll_head_ + preroll_size_) % cap] = pt;
    if (preroll_size_ < cap) ++preroll_size_;
    else preroll_head_ = (preroll_head_ + 1) % cap;
  }
}

std::vector<GestureEvent> GestureRecognizer::push(const MotionSample& s) {
  if (!std::isfinite(s.t) || !std::isfinite(s.q_last) || !finite_pose(s.X_world_tcp)) {
    throw std::invalid_argument("GestureRecognizer::push: non-finite sample");
  }
  std::vector<GestureEvent> out;
  if (!has_prev_) {
    has_prev_ = true;
    prev_ = s;
    quiet_run_ = true;
    quiet_start_ = s.t;
    standstill_.reset();
    standstill_.add(s, 0.0, config_.standstill_pose_window_s);
    store_point(s, true);
    return out;
  }
  const double dt = s.t - prev_.t;
  if (!(dt > 0)) throw std::invalid_argument("GestureRecognizer::push: time does not increase");

  const Eigen::Vector3d v_raw = (s.X_world_tcp.translation() - prev_.X_world_tcp.translation()) / dt;
  const Eigen::Vector3d w_raw = rotation_vector(s.X_world_tcp.linear() * prev_.X_world_tcp.linear().transpose()) / dt;
  const double a = config_.velocity_filter_tau_s > 0 ? 1.0 - std::exp(-dt / config_.velocity_filter_tau_s) : 1.0;
  v1_ += a * (v_raw - v1_);
  v2_ += a * (v1_ - v2_);
  w1_ += a * (w_raw - w1_);
  w2_ += a * (w1_ - w2_);
  speed_ = v2_.norm();
  rate_ = w2_.norm();
  const bool rest_ended = track_rest(s);
  prev_ = s;

  const bool quiet = speed_ < config_.standstill_enter_speed_mps && rate_ < config_.standstill_enter_rate_radps;
  const bool loud = speed_ > config_.standstill_leave_speed_mps || rate_ > config_.standstill_leave_rate_radps;
  const double window = config_.standstill_pose_window_s;

  switch (state_) {
    case State::Unknown:
      store_point(s, false);
      if (!quiet) {
        quiet_run_ = false;
        break;
      }
      if (!quiet_run_) {
        quiet_run_ = true;
        quiet_start_ = s.t;
        standstill_.reset();
      }
      standstill_.add(s, dt, window);
      if (s.t - quiet_start_ >= config_.standstill_min_duration_s) {
        state_ = State::Standstill;
        last_quiet_t_ = s.t;
      }
      break;

    case State::Standstill:
      if (quiet) {
        standstill_.add(s, dt, window);
        last_quiet_t_ = s.t;
      }
      if (!loud) {
        if (auto e = track_stir(s, quiet)) out.push_back(std::move(*e));
        store_point(s, false);
        break;
      }
      stir_ = {};  // a motion: its segment has the stir's path in its pre-roll
      // Motion starts: the segment begins with the pre-roll (the path while the filter lagged).
      before_ = standstill_;
      segment_t_start_ = last_quiet_t_;
      segment_size_ = 0;
      truncated_ = false;
      // After a motion that ended away from its start and a short pause, keep its path in front.
      // The pause: from the end of that motion to the last quiet sample before this one (the
      // time it took to get loud is motion, slow at a turning point).
      merging_ = merge_pending_ && last_quiet_t_ - merge_t_end_ <= config_.merge_max_pause_s;
      merge_pending_ = false;
      merge_first_ = merging_ ? merge_n_ : 0;
      segment_size_ = merge_first_;
      for (int i = 0; i < preroll_size_; ++i) {
        const PathPoint& pt = preroll_[(preroll_head_ + i) % static_cast<int>(preroll_.size())];
        if (pt.t >= last_quiet_t_ - config_.preroll_s) segment_[segment_size_++] = pt;
      }
      preroll_head_ = preroll_size_ = 0;
      state_ = State::Motion;
      quiet_run_ = false;
      rest_n_ = 0;
      exc_p_ = exc_q_ = exc_tilt_ = 0;
      store_point(s, true);
      break;

    case State::Motion: {
      if (s.t - segment_t_start_ > config_.max_segment_duration_s) truncated_ = true;
      if (!truncated_) store_point(s, false);
      if (rest_ended) {
        // A rest back home: the motion ended when the rest began. The velocity filter still
        // carries the motion (after an abrupt stop for ~0.35 s): it restarts from rest.
        after_ = rest_;
        out.push_back(end_motion(rest_t0_, s.t, rest_points_));
        merge_pending_ = false;
        enter_standstill(s, rest_);
        v1_.setZero();
        v2_.setZero();
        w1_.setZero();
        w2_.setZero();
        speed_ = rate_ = 0;
        break;
      }
      if (!quiet) {
        quiet_run_ = false;
        break;
      }
      if (!quiet_run_) {
        quiet_run_ = true;
        quiet_start_ = s.t;
        points_at_quiet_ = segment_size_;
        after_.reset();
      }
      after_.add(s, dt, window);
      if (s.t - quiet_start_ >= config_.standstill_min_duration_s) {
        out.push_back(end_motion(quiet_start_, s.t, points_at_quiet_));
        // Ended away from its start: perhaps the slow turning point of a pin or twist. Its path
        // stays at the front of the buffer for a merge with the next motion.
        const Eigen::Vector3d z_after = after_.q.toRotationMatrix().col(2);
        merge_pending_ = !truncated_ && config_.merge_max_pause_s > 0 && out.back().verdict != SegmentVerdict::Gesture &&
                         !is_home(after_.p, after_.q_last, z_after, before_, exc_p_, exc_q_, exc_tilt_) &&
                         !(merging_ && is_home(after_.p, after_.q_last, z_after, merge_before_, mexc_p_, mexc_q_, mexc_tilt_));
        if (merge_pending_) {
          if (merge_first_ > 0) std::copy(segment_.begin() + merge_first_, segment_.begin() + points_at_quiet_, segment_.begin());
          merge_n_ = points_at_quiet_ - merge_first_;
          merge_before_ = before_;
          merge_t_start_ = segment_t_start_;
          merge_t_end_ = quiet_start_;
          mexc_p_ = exc_p_;
          mexc_q_ = exc_q_;
          mexc_tilt_ = exc_tilt_;
        }
        merging_ = false;
        merge_first_ = 0;
        enter_standstill(s, after_);
      }
      break;
    }
  }
  return out;
}

std::vector<GestureEvent> GestureRecognizer::finish() {
  std::vector<GestureEvent> out;
  if (state_ == State::Motion) {
    after_.reset();
    after_.add(prev_, 0.0, config_.standstill_pose_window_s);
    GestureEvent e = classify(prev_.t, prev_.t, merge_first_, segment_size_, before_, segment_t_start_);
    e.verdict = SegmentVerdict::Guiding;
    e.kind = GestureKind::Guiding;
    e.confidence = 0;
    e.reason = "the stream ended during a motion (a gesture ends in a standstill)";
    out.push_back(std::move(e));
  }
  reset();
  return out;
}

std::optional<GestureEvent> GestureRecognizer::track_stir(const MotionSample& s, bool quiet) {
  const RecognizerConfig& c = config_;
  const Eigen::Vector3d p = s.X_world_tcp.translation();
  Stir& k = stir_;
  const double radius = c.end_rest_radius_m;
  if (!k.active) {
    if (standstill_.n == 0) return std::nullopt;
    // The standstill's mean follows a slow stir (it averages quiet samples): the reference is
    // its value when the TCP was last within half the rest radius of it.
    if ((p - standstill_.p).norm() <= 0.5 * radius || !k.has_calm) {
      k.calm = standstill_;
      k.has_calm = true;
      return std::nullopt;
    }
    if ((p - k.calm.p).norm() <= radius) return std::nullopt;
    const PoseMean calm = k.calm;
    k = {};
    k.active = true;
    k.t_start = s.t;
    k.before = calm;
    k.z_axis0 = calm.pose().linear().col(2);
    k.z_min = k.z_max = calm.p.z();
    k.rest_p = p;
    k.t_rest = s.t;
  }
  // At rest: within half the rest radius for a standstill's length (a slow pin lingers at its
  // turning point; the rest radius alone would end it there).
  if ((p - k.rest_p).norm() > 0.5 * radius || !quiet) {
    k.rest_p = p;
    k.t_rest = s.t;
  }
  const Eigen::Vector3d& p0 = k.before.p;
  k.z_min = std::min(k.z_min, p.z());
  k.z_max = std::max(k.z_max, p.z());
  k.lateral = std::max(k.lateral, (p - p0).head<2>().norm());
  k.twist = std::max(k.twist, std::abs(s.q_last - k.before.q_last));
  k.tilt = std::max(k.tilt, std::acos(std::clamp(s.X_world_tcp.linear().col(2).dot(k.z_axis0), -1.0, 1.0)));
  if (s.t - k.t_rest < c.standstill_min_duration_s) return std::nullopt;
  // A rest away from the start within a pin's duration: its turning point; it goes on.
  const double extent = std::max(k.before.p.z() - k.z_min, k.z_max - k.before.p.z());
  if (ratio((p - k.before.p).norm(), extent) > c.pin_max_return_ratio && s.t - k.t_start < c.pin_max_duration_s) {
    k.t_rest = s.t;
    return std::nullopt;
  }
  k.active = false;  // at rest again for a standstill's length: the stir is over
  k.has_calm = false;
  const double depth = p0.z() - k.z_min, height = k.z_max - p0.z();
  const bool down = depth >= height;
  const double amplitude = std::max(depth, height), overshoot = std::min(depth, height);
  const double duration = k.t_rest - k.t_start, net = (p - p0).norm();
  // A pin in everything but depth, and at least pin_stir_min_fraction of its depth; the duration
  // is counted from 1.5 mm out.
  if (amplitude < c.pin_stir_min_fraction * c.pin_min_depth_m || amplitude >= c.pin_min_depth_m) return std::nullopt;
  if (duration > c.pin_max_duration_s || ratio(k.lateral, amplitude) > c.pin_max_lateral_ratio ||
      ratio(overshoot, amplitude) > c.pin_max_overshoot_ratio || ratio(net, amplitude) > c.pin_max_return_ratio ||
      k.twist > c.pin_max_twist_rad || k.tilt > c.pin_max_tilt_rad)
    return std::nullopt;
  GestureEvent e;
  e.verdict = SegmentVerdict::Rejected;
  e.kind = down ? GestureKind::PinDown : GestureKind::PinUp;
  e.t_start = k.t_start;
  e.t_end = k.t_rest;
  e.t_detected = s.t;
  e.X_world_tcp_before = k.before.pose();
  e.q_last_before = k.before.q_last;
  e.X_world_tcp_after = s.X_world_tcp;
  GestureFeatures& f = e.features;
  f.duration_s = duration;
  f.depth_m = depth;
  f.height_m = height;
  f.vertical_extent_m = depth + height;
  f.lateral_m = k.lateral;
  f.net_displacement_m = net;
  f.tilt_rad = k.tilt;
  f.twist_rad = k.twist;
  e.confidence = std::min(0.5 * amplitude / c.pin_min_depth_m, std::nextafter(0.5, 0.0));
  e.reason = std::string(to_string(e.kind)) + " rejected: " + (down ? "depth " : "height ") + format_value(amplitude, Unit::Metre) +
             " below minimum " + format_value(c.pin_min_depth_m, Unit::Metre);
  return e;
}

}  // namespace ersa
