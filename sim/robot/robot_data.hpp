// Mutable work space for the algorithms over a RobotModel: preallocated KDL solvers and arrays,
// so that the per-step calls do not allocate. One RobotData per thread.
#pragma once

#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>
#include <memory>
#include <vector>

#include "robot/robot_model.hpp"

namespace ersa::robot {

struct RobotData {
  explicit RobotData(const RobotModel& model);

  std::shared_ptr<const KDL::Chain> chain;  // shared with the model, so either may outlive the other
  KDL::ChainFkSolverPos_recursive fk;
  KDL::ChainJntToJacSolver jacobian;
  KDL::ChainDynParam dynamics;
  KDL::ChainIkSolverPos_LMA lma;
  int flange_segment = 0;  // number of chain segments from the base to the flange link

  KDL::JntArray q, qd, tau, q_out;
  KDL::Jacobian J;
  KDL::JntSpaceInertiaMatrix M;
  KDL::Frame frame;

  // Fixed restart seeds for the inverse kinematics (deterministic, inside the joint limits).
  std::vector<Vector7d> ik_seeds;
  // Output of link_poses(): X_base_link for every link of the model.
  std::vector<Eigen::Isometry3d> X_base_link;
};

}  // namespace ersa::robot
