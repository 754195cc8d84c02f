// The World itself: made from the scenario and the robot model, its robot state, the arm's
// control inputs and the state hash. Its other concerns have their own files (world_bullet.hpp).
#include "world/world.hpp"

#include <cmath>
#include <stdexcept>

#include "world/world_bullet.hpp"

namespace world {

using namespace detail;

Eigen::Isometry3d pose_of(const PoseConfig& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(p.xyz[0], p.xyz[1], p.xyz[2]);
  X.linear() = (Eigen::AngleAxisd(p.rpy[2], Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(p.rpy[1], Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(p.rpy[0], Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return X;
}

ersa::Expected<std::unique_ptr<World>> World::create(const CellConfig& scenario) {
  try {
    auto model = ersa::robot::RobotModel::load(resolve_urdf_path(scenario));
    // A start configuration outside the joint limits would be pushed back by the limit
    // constraints with the arm through the table on the way: refuse it by name.
    const auto& q0 = scenario.robot.initial_q;
    for (int i = 0; i < 7 && i < int(q0.size()); ++i) {
      const double lo = model.q_lower()[i], hi = model.q_upper()[i];
      if (!(q0[i] >= lo && q0[i] <= hi))
        return ersa::make_error("robot.initial_q[" + std::to_string(i) + "]: " + ersa::fields::format_plain(q0[i]) +
                                " rad lies outside the joint limits [" + ersa::fields::format_plain(lo) + ", " +
                                ersa::fields::format_plain(hi) + "] rad of joint " + std::to_string(i + 1));
    }
    return std::make_unique<World>(scenario, std::move(model));
  } catch (const std::exception& e) {
    return ersa::make_error(e.what());
  }
}

static Eigen::Vector3d gravity_in_base(const CellConfig& s) {
  const Eigen::Vector3d g(s.physics.gravity[0], s.physics.gravity[1], s.physics.gravity[2]);
  return pose_of(s.robot.base).linear().transpose() * g;
}

World::World(const CellConfig& scenario, ersa::robot::RobotModel model)
    : scenario_(scenario),
      model_(std::move(model)),
      bt_(std::make_unique<Bullet>()),
      dyn_(model_, gravity_in_base(scenario_)),
      arm_(model_) {
  auto tree = build_body_tree(model_);
  if (!tree) throw std::runtime_error(tree.error().message);
  tree_ = std::move(*tree);
  X_world_base_ = pose_of(scenario_.robot.base);
  gripper_cfg_.force = scenario_.robot.grip_force;
  gripper_cfg_.speed = scenario_.robot.finger_speed;

  const auto& ph = scenario_.physics;
  auto& w = bt_->world;
  w.setGravity(btVector3(ph.gravity[0], ph.gravity[1], ph.gravity[2]));
  btContactSolverInfo& si = w.getSolverInfo();
  si.m_numIterations = ph.solver_iterations;
  si.m_erp = ph.erp2;
  si.m_erp2 = ph.erp2;
  si.m_frictionERP = ph.friction_erp;
  si.m_restitution = ph.restitution;
  si.m_splitImpulse = 0;  // measured: made no difference; off keeps one code path
  si.m_solverMode = SOLVER_USE_2_FRICTION_DIRECTIONS;
  if (ph.warm_starting) si.m_solverMode |= SOLVER_USE_WARMSTARTING | SOLVER_USE_ARTICULATED_WARMSTARTING;
  si.m_timeStep = ph.dt;
  si.m_leastSquaresResidualThreshold = ph.solver_residual;  // 0: every step runs all iterations

  contacts_.reserve(256);
  build_static();
  build_robot();

  Vector7d q0;
  for (int i = 0; i < 7; ++i) q0[i] = scenario_.robot.initial_q[i];
  reset_arm(q0);
  set_gripper(ersa::ToolState::Open);
  for (int i = 0; i < 2 && i < int(finger_body_.size()); ++i) {
    bt_->mb->setJointPos(finger_body_[i], tree_.bodies[finger_body_[i]].upper);
  }
  bt_->mb->forwardKinematics(bt_->scratch_q, bt_->scratch_m);
  bt_->mb->updateCollisionObjectWorldTransforms(bt_->scratch_q, bt_->scratch_m);
}

World::~World() {
  release_grasp_lock();
  for (auto& o : objects_) bt_->world.removeRigidBody(o->body.get());
}

btMultiBodyDynamicsWorld& World::bullet() { return bt_->world; }

btMultiBody& World::multibody() { return *bt_->mb; }

void World::set_joint_friction_enabled(bool on) {
  friction_on_ = on;
  quiet_steps_ = 0;
  for (std::size_t k = 0; k < bt_->friction_motors.size(); ++k)
    bt_->friction_motors[k]->setMaxAppliedImpulse(on ? bt_->friction_torque[k] * dt() : 0.0);
}

void World::arm_guiding() {
  arm_.guiding();
  set_joint_friction_enabled(true);
}

void World::arm_hold() {
  arm_.hold(q_, time_);
  set_joint_friction_enabled(false);
}

void World::reset_arm(const Vector7d& q) {
  cancel_group();
  release_grasp_lock();  // the object stays where it is, as the pads' contacts would leave it
  btMultiBody* mb = bt_->mb.get();
  for (int k = 0; k < 7; ++k) {
    mb->setJointPos(arm_body_[k], q[k]);
    mb->setJointVel(arm_body_[k], 0.0);
  }
  mb->forwardKinematics(bt_->scratch_q, bt_->scratch_m);
  mb->updateCollisionObjectWorldTransforms(bt_->scratch_q, bt_->scratch_m);
  read_state();
  arm_.hold(q, time_);
  set_joint_friction_enabled(false);
  quiet_steps_ = 0;
}

void World::apply_flange_force(const Eigen::Vector3d& f, const Eigen::Vector3d& p) {
  // The flange body's COM is where Bullet applies link forces; add the moment about it.
  const Eigen::Vector3d com = eig(bt_->mb->localPosToWorld(flange_body_, btVector3(0, 0, 0)));
  ext_force_ += f;
  ext_torque_ += (p - com).cross(f);
}

void World::apply_flange_torque(const Eigen::Vector3d& t) { ext_torque_ += t; }

void World::apply_body_force(int body, const Eigen::Vector3d& f) {
  if (body >= 0 && body < bt_->mb->getNumLinks()) {
    bt_->mb->addLinkForce(body, bt(f));
    inputs_ = inputs_ * 31 + std::uint64_t(body + 1);
    mix_input(f);
  }
}

bool World::apply_object_force(int id, const Eigen::Vector3d& f) {
  for (auto& o : objects_)
    if (o->id == id) {
      o->body->applyCentralForce(bt(f));  // cleared by Bullet after the step
      o->body->activate();                // wakes it when it sleeps (object_sleeping)
      inputs_ = inputs_ * 31 + std::uint64_t(id);
      mix_input(f);
      return true;
    }
  return false;
}

void World::read_state() {
  for (int k = 0; k < 7; ++k) {
    q_[k] = bt_->mb->getJointPos(arm_body_[k]);
    qd_[k] = bt_->mb->getJointVel(arm_body_[k]);
  }
}

Eigen::Isometry3d World::X_world_tcp() const { return X_world_base_ * dyn_.X_base_tcp(q_); }

Eigen::Isometry3d World::X_world_flange() const {
  return X_world_link_bullet(model_.links()[model_.flange_link()].name);
}

Eigen::Isometry3d World::X_world_link_bullet(const std::string& link) const {
  int body;
  Eigen::Isometry3d X_body_link;
  if (!tree_.find_frame(link, &body, &X_body_link)) throw std::runtime_error("unknown link '" + link + "'");
  const TreeBody& b = body < 0 ? tree_.base : tree_.bodies[body];
  btTransform T;
  if (body < 0) T = bt_->mb->getBaseWorldTransform();
  else T = bt_->mb->getLink(body).m_cachedWorldTransform;
  return eig(T) * Eigen::Translation3d(-b.com) * X_body_link;
}

std::uint64_t World::state_hash() const {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&h](double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    for (int i = 0; i < 8; ++i) {
      h ^= (bits >> (8 * i)) & 0xff;
      h *= 1099511628211ull;
    }
  };
  mix(time_);
  const btMultiBody* mb = bt_->mb.get();
  for (int i = 0; i < mb->getNumLinks(); ++i) {
    mix(mb->getJointPos(i));
    mix(mb->getJointVel(i));
  }
  for (const auto& o : objects_) {
    mix(double(o->id));
    const btTransform& T = o->body->getWorldTransform();
    for (int r = 0; r < 3; ++r) {
      mix(T.getOrigin()[r]);
      for (int c = 0; c < 3; ++c) mix(T.getBasis()[r][c]);
      mix(o->body->getLinearVelocity()[r]);
      mix(o->body->getAngularVelocity()[r]);
    }
  }
  return h;
}

}  // namespace world
