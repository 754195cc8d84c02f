#include "ersa/recognizer.hpp"
#include "ersa/fields_json.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace ersa {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMaxSmoothingRateHz = 1000.0;  // path smoothing keeps every sample up to this rate

// Parameter table: one place for names, JSON keys and member pointers.

enum class Unit { Metre, Radian, Second, Ratio };

// One test of a segment against a limit: value >= limit (is_min) or value <= limit.
struct Criterion {
  const char* what;
  double value;
  double limit;
  bool is_min;
  Unit unit;
};

std::string format_value(double v, Unit u) {
  char buf[64];
  switch (u) {
    case Unit::Metre: std::snprintf(buf, sizeof buf, "%.1f mm", v * 1000.0); break;
    case Unit::Radian: std::snprintf(buf, sizeof buf, "%.0f deg", v * 180.0 / kPi); break;
    case Unit::Second: std::snprintf(buf, sizeof buf, "%.2f s", v); break;
    case Unit::Ratio: std::snprintf(buf, sizeof buf, "%.2f", v); break;
  }
  return buf;
}

struct Evaluation {
  bool pass = true;
  bool near = true;
  double confidence = 1.0;
  std::string failures;
};

Evaluation evaluate(const std::vector<Criterion>& cs, const RecognizerConfig& c) {
  Evaluation e;
  double min_margin = 1.0;
  for (const Criterion& k : cs) {
    const double v = std::isfinite(k.value) ? k.value : 1e300;
    const bool ok = k.is_min ? v >= k.limit : v <= k.limit;
    const bool near = k.is_min ? v >= c.near_min_factor * k.limit : v <= c.near_max_factor * k.limit;
    const double scale = std::max(std::abs(k.limit), 1e-12);
    const double margin = k.is_min ? (v - k.limit) / scale : (k.limit - v) / scale;
    min_margin = std::min(min_margin, std::clamp(margin, -1.0, 1.0));
    if (!ok) {
      e.pass = false;
      if (!e.failures.empty()) e.failures += "; ";
      e.failures += std::string(k.what) + " " + format_value(v, k.unit) + (k.is_min ? " below minimum " : " above maximum ") +
                    format_value(k.limit, k.unit);
    }
    e.near = e.near && near;
  }
  e.confidence = std::clamp(0.5 + 0.5 * min_margin, 0.0, 1.0);
  if (!e.pass) e.confidence = std::min(e.confidence, std::nextafter(0.5, 0.0));  // a failed check stays below 0.5
  return e;
}

double ratio(double num, double den) { return den > 1e-9 ? num / den : (num > 0 ? 1e300 : 0.0); }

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
  }
  return "guiding";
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

GestureRecognizer::GestureRecognizer(const RecognizerConfig& config) {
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

  struct Candidate {
    GestureKind kind;
    Evaluation eval;
  };
  const Candidate candidates[] = {
      {GestureKind::PinDown, evaluate(pin(f.depth_m, f.height_m, "depth"), c)},
      {GestureKind::PinUp, evaluate(pin(f.height_m, f.depth_m, "height"), c)},
      {GestureKind::TwistCw, evaluate(twist(twist_pos, twist_neg), c)},
      {GestureKind::TwistCcw, evaluate(twist(twist_neg, twist_pos), c)},
      {GestureKind::Circle, evaluate(circle, c)},
  };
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
