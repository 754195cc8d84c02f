// Inverse kinematics for the TCP: the solution within the joint limits nearest the current
// configuration, or a reason why there is none. Never a silent approximation.
#pragma once

#include <string>

#include "robot/kinematics.hpp"

namespace ersa::robot {

enum class IkStatus { ok, unreachable, joint_limits };
const char* to_string(IkStatus status);

struct IkOptions {
  double position_tolerance = 1e-5;     // m: accepted only below this
  double orientation_tolerance = 1e-4;  // rad
  bool restarts = true;                 // try the fixed seed set when the current q fails
  int min_candidates = 3;               // stop restarting after this many valid solutions
  bool nearest = true;                  // slide along the self-motion towards q_current
};

struct IkResult {
  IkStatus status = IkStatus::unreachable;
  Vector7d q = Vector7d::Zero();  // the solution when ok()
  PoseError error;                // of the returned q, or of the best failed attempt
  int attempts = 0;               // seeds tried
  bool ok() const { return status == IkStatus::ok; }
  std::string message() const;
};

IkResult solve_ik(const RobotModel& model, RobotData& data, const Eigen::Isometry3d& X_base_tcp_target,
                  const Vector7d& q_current, const IkOptions& options = {});

}  // namespace ersa::robot
