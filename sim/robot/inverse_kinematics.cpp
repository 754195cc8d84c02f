#include "robot/inverse_kinematics.hpp"

#include <cmath>
#include <cstdio>

namespace ersa::robot {

const char* to_string(IkStatus status) {
  switch (status) {
    case IkStatus::ok: return "ok";
    case IkStatus::unreachable: return "unreachable";
    case IkStatus::joint_limits: return "joint limits";
  }
  return "?";
}

std::string IkResult::message() const {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s (position error %.3g m, orientation error %.3g rad, %d attempts)",
                to_string(status), error.position, error.orientation, attempts);
  return buf;
}

namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;
constexpr double kTwoPi = 6.283185307179586;

// Task error as a twist in base axes: (p_target - p, rotation vector of R_target R^T).
Vector6d twist_error(const Eigen::Isometry3d& X, const Eigen::Isometry3d& X_target) {
  Vector6d e;
  e.head<3>() = X_target.translation() - X.translation();
  const Eigen::AngleAxisd aa(X_target.linear() * X.linear().transpose());
  e.tail<3>() = aa.angle() * aa.axis();
  return e;
}

// Damped pseudo-inverse of the 6x7 Jacobian.
Eigen::Matrix<double, 7, 6> pinv(const Matrix67d& J, double lambda) {
  const Eigen::Matrix<double, 6, 6> A = J * J.transpose() + lambda * lambda * Eigen::Matrix<double, 6, 6>::Identity();
  return J.transpose() * A.ldlt().solve(Eigen::Matrix<double, 6, 6>::Identity());
}

bool within_limits(const RobotModel& model, const Vector7d& q) {
  return ((q - model.q_lower()).array() >= 0.0).all() && ((model.q_upper() - q).array() >= 0.0).all();
}

// Shift each angle by multiples of 2 pi into the limits when that is possible.
void wrap_into_limits(const RobotModel& model, Vector7d& q) {
  for (int k = 0; k < 7; ++k) {
    while (q[k] > model.q_upper()[k] && q[k] - kTwoPi >= model.q_lower()[k]) q[k] -= kTwoPi;
    while (q[k] < model.q_lower()[k] && q[k] + kTwoPi <= model.q_upper()[k]) q[k] += kTwoPi;
  }
}

class Solver {
 public:
  Solver(const RobotModel& model, RobotData& data, const Eigen::Isometry3d& target, const Vector7d& q_current,
         const IkOptions& options)
      : model_(model), data_(data), target_(target), q_current_(q_current), opt_(options) {
    const Eigen::Matrix3d& R = target.linear();
    target_kdl_ = KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)),
                             KDL::Vector(target.translation().x(), target.translation().y(), target.translation().z()));
  }

  bool accurate(const PoseError& e) const {
    return e.position < opt_.position_tolerance && e.orientation < opt_.orientation_tolerance;
  }

  PoseError error_at(const Vector7d& q) { return pose_error(X_base_tcp(model_, data_, q), target_); }

  // Newton steps on the task error; returns the final error.
  PoseError polish(Vector7d& q, int iterations) {
    Matrix67d J;
    for (int i = 0; i < iterations; ++i) {
      const Vector6d e = twist_error(X_base_tcp(model_, data_, q), target_);
      if (e.head<3>().norm() < 1e-13 && e.tail<3>().norm() < 1e-13) break;
      tcp_jacobian(model_, data_, q, J);
      q += pinv(J, 1e-6) * e;
    }
    return error_at(q);
  }

  // Move along the self-motion manifold towards q_current, pushing out of joint-limit
  // violations, keeping the task error at zero. Reverts if accuracy is lost.
  void slide_to_nearest(Vector7d& q) {
    Matrix67d J;
    const Vector7d margin = 1e-3 * Vector7d::Ones();
    for (int it = 0; it < 40; ++it) {
      tcp_jacobian(model_, data_, q, J);
      const Eigen::Matrix<double, 7, 6> Jp = pinv(J, 1e-4);
      const Matrix7d N = Matrix7d::Identity() - Jp * J;
      const Vector7d clamped = q.cwiseMax(model_.q_lower() + margin).cwiseMin(model_.q_upper() - margin);
      // N is a projector: a step near 1 is the minimiser of the linearised distance.
      Vector7d dq = 0.7 * N * ((q_current_ - q) + (clamped - q));
      const double n = dq.norm();
      if (n < 1e-7) break;  // sub-microradian: nothing left to gain
      if (n > 0.2) dq *= 0.2 / n;
      Vector7d q_new = q + dq;
      if (!accurate(polish(q_new, 6))) break;
      q = q_new;
    }
  }

  // One attempt from a seed. Returns true when the pose is reached (limits checked by caller).
  bool attempt(const Vector7d& seed, Vector7d& q, PoseError& err) {
    for (int k = 0; k < 7; ++k) data_.q(k) = seed[k];
    data_.lma.CartToJnt(data_.q, target_kdl_, data_.q_out);  // accuracy is checked below
    for (int k = 0; k < 7; ++k) q[k] = data_.q_out(k);
    err = polish(q, 20);
    if (!accurate(err)) return false;
    wrap_into_limits(model_, q);
    if (opt_.nearest) {
      Vector7d q_slide = q;
      slide_to_nearest(q_slide);
      const PoseError e2 = error_at(q_slide);
      if (accurate(e2)) {
        q = q_slide;
        err = e2;
      }
    }
    return true;
  }

  IkResult run() {
    IkResult result;
    if (model_.has_reach_bound()) {
      const Eigen::Vector3d p_wrist = target_ * (model_.X_flange_tcp().inverse() * model_.p_flange_wrist());
      const double d = (p_wrist - model_.p_base_shoulder()).norm();
      if (d > model_.max_shoulder_wrist_distance() + 1e-9) {
        result.status = IkStatus::unreachable;
        result.error.position = d - model_.max_shoulder_wrist_distance();
        result.error.orientation = 0.0;
        return result;
      }
    }
    bool reached_any = false;
    bool have_best = false;
    double best_dist = 0.0;
    PoseError best_fail{1e300, 1e300};
    auto consider = [&](const Vector7d& seed) {
      Vector7d q;
      PoseError err;
      ++result.attempts;
      const bool reached = attempt(seed, q, err);
      if (!reached) {
        if (err.position + err.orientation < best_fail.position + best_fail.orientation) best_fail = err;
        return false;
      }
      reached_any = true;
      if (!within_limits(model_, q)) return false;
      const double dist = (q - q_current_).norm();
      if (!have_best || dist < best_dist) {
        have_best = true;
        best_dist = dist;
        result.q = q;
        result.error = err;
      }
      return true;
    };
    int candidates = consider(q_current_) ? 1 : 0;
    if (candidates == 0 && opt_.restarts) {
      for (const Vector7d& seed : data_.ik_seeds) {
        if (consider(seed)) ++candidates;
        if (candidates >= opt_.min_candidates) break;
      }
    }
    if (have_best) {
      result.status = IkStatus::ok;
    } else {
      result.status = reached_any ? IkStatus::joint_limits : IkStatus::unreachable;
      if (!reached_any) result.error = best_fail;
    }
    return result;
  }

 private:
  const RobotModel& model_;
  RobotData& data_;
  const Eigen::Isometry3d& target_;
  const Vector7d& q_current_;
  const IkOptions& opt_;
  KDL::Frame target_kdl_;
};

}  // namespace

IkResult solve_ik(const RobotModel& model, RobotData& data, const Eigen::Isometry3d& X_base_tcp_target,
                  const Vector7d& q_current, const IkOptions& options) {
  return Solver(model, data, X_base_tcp_target, q_current, options).run();
}

}  // namespace ersa::robot
