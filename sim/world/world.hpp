// The live study cell: a btMultiBodyDynamicsWorld (double precision, fixed dt) built from a
// Scenario and the robot model. One step() = controllers -> torques -> one Bullet step ->
// state read-back -> contacts -> the after-step rules (a task's arrivals and attendant, which
// live above the world in sim/task). Settings and their reasons: docs/physics.md.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ersa/expected.hpp"
#include "ersa/pose.hpp"
#include "robot/robot_model.hpp"
#include "world/arm_dynamics.hpp"
#include "world/body_tree.hpp"
#include "world/physics_faults.hpp"
#include "world/controllers/arm_controller.hpp"
#include "world/scenario.hpp"

class btMultiBodyDynamicsWorld;
class btMultiBody;
class btCollisionObject;

namespace world {


struct ObjectState {
  int id = -1;
  std::string class_name;
  int class_index = -1;  // in cell().object_classes
  Eigen::Isometry3d X_world_object = Eigen::Isometry3d::Identity();  // centre of the object
  Eigen::Vector3d v_world = Eigen::Vector3d::Zero(), w_world = Eigen::Vector3d::Zero();
};

// One touching pair in the last step between a robot body and something else.
struct ContactEvent {
  int robot_body = -1;              // index into body_tree().bodies, -1 the base
  BodyKind other = BodyKind::None;
  int object_id = -1;               // when other == Object
  Eigen::Vector3d p_world = Eigen::Vector3d::Zero();
  double normal_force = 0.0;        // N, summed over the pair's contact points
  bool pad = false;                 // the robot shape touching is a gripper pad
};

// What lies under a point: the first non-robot surface straight down (World::surface_below).
struct SurfaceBelow {
  BodyKind kind = BodyKind::None;  // None: nothing below
  int object_id = -1;              // when kind == Object
  double z = 0.0;                  // height of the surface hit
};

struct GripperConfig {
  double force = 30.0;  // N cap per finger
  double speed = 0.05;  // m/s per finger
};

// A scenario pose (xyz, roll-pitch-yaw about fixed x, y, z) as a transform.
Eigen::Isometry3d pose_of(const PoseConfig& pose);

class World {
 public:
  // Loads the robot model from the scenario's URDF.
  static ersa::Expected<std::unique_ptr<World>> create(const CellConfig& cell);
  World(const CellConfig& cell, ersa::robot::RobotModel model);  // throws std::runtime_error
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  void step();
  void step_for(double seconds);
  // Called after every step() with the world's new state (e.g. a motion recording); it must only
  // read the world. An empty function removes it.
  void set_step_observer(std::function<void(const World&)> observer) { step_observer_ = std::move(observer); }
  // A rule that changes the world between physics steps (a task's arrivals and attendant,
  // sim/task): it runs at the end of every step, skipped quiet steps and the steps inside a
  // free-step group included, before the step observer, in the order the rules were added.
  // Returns the handle remove_after_step takes. Rules are added before stepping, not from a rule.
  int add_after_step(std::function<void(World&)> rule);
  void remove_after_step(int handle);
  double time() const { return time_; }
  std::int64_t step_count() const { return steps_; }
  double dt() const { return scenario_.physics.dt; }
  const CellConfig& cell() const { return scenario_; }
  const ersa::robot::RobotModel& robot_model() const { return model_; }
  const BodyTree& body_tree() const { return tree_; }

  // ---- robot state (after the last step)
  const Vector7d& q() const { return q_; }
  const Vector7d& qd() const { return qd_; }
  double finger_position(int i) const;  // each finger's joint (m, 0 = closed)
  double finger_opening() const;        // distance between the pads (m)
  // The opening as the gripper reports it (what a session log records): closed on nothing, the
  // finger joints sit up to about 0.1 mm past their limit (Bullet's limit rows are soft), which the real
  // gripper's encoder reports as 0. A negative opening is refused by the session-log reader.
  double gripper_reading() const { return std::max(0.0, finger_opening()); }
  Eigen::Isometry3d X_world_tcp() const;     // forward kinematics of the robot model
  Eigen::Isometry3d X_world_flange() const;
  Eigen::Isometry3d X_world_link_bullet(const std::string& link) const;  // from Bullet's own state
  const Eigen::Isometry3d& X_world_base() const { return X_world_base_; }
  ersa::ToolState tool_state() const { return gripper_closed_ ? ersa::ToolState::Closed : ersa::ToolState::Open; }
  // An object both pads touch while the gripper is commanded closed and that keeps the pads at
  // least 5 mm apart (closed pads resting on a top face do not hold it): its id, or -1.
  int held_object() const;
  // The object the grasp lock holds (PhysicsConfig::grasp_lock), or -1: while it holds, the
  // pads' contacts are reported as two pad contacts at the grip force.
  int grasp_locked_object() const;

  // ---- control
  ArmController& arm() { return arm_; }
  const ArmController& arm() const { return arm_; }
  ArmDynamics& dynamics() { return dyn_; }
  void set_gripper(ersa::ToolState state);
  GripperConfig& gripper_config() { return gripper_cfg_; }
  void set_joint_friction_enabled(bool on);  // on in guiding mode (set by arm_guiding())
  void arm_guiding();                        // guiding mode + joint friction
  void arm_hold();                           // hold the current configuration, no friction
  // Teleport the arm (zero velocity) and hold there; fingers keep their state.
  void reset_arm(const Vector7d& q);
  // A force at a world point of the flange body, applied during the next step only.
  void apply_flange_force(const Eigen::Vector3d& f_world, const Eigen::Vector3d& p_world);
  void apply_flange_torque(const Eigen::Vector3d& t_world);
  // A force at the centre of mass of robot body `body` (body_tree() index) during the next step
  // (the operator's other hand on the elbow).
  void apply_body_force(int body, const Eigen::Vector3d& f_world);
  // A force on an object's centre during the next step (a disturbance in tests, a bump).
  bool apply_object_force(int id, const Eigen::Vector3d& f_world);

  // ---- objects
  int spawn_object(const std::string& class_name, const Eigen::Isometry3d& X_world_object);
  bool remove_object(int id);
  std::vector<ObjectState> objects() const;
  std::optional<ObjectState> object(int id) const;
  std::size_t object_count() const { return objects_.size(); }
  // Fast ground-truth access for per-step rules: (id, role, position, speed) without allocation.
  template <class F> void for_each_object(F&& f) const;
  // The same for drawing: (id, index of the class in cell().object_classes, X_world_object).
  template <class F> void for_each_object_pose(F&& f) const;

  const std::vector<ContactEvent>& contacts() const { return contacts_; }
  // Whether any robot body (gripper included) touched the object in the last step.
  bool touches_robot(int object_id) const;
  // The surface straight below `p_world` (a ray down, first hit), ignoring the robot and object `except_id`.
  SurfaceBelow surface_below(const Eigen::Vector3d& p_world, int except_id = -1) const;
  // Bottom of an object (its lowest point, for boxes and upright or tilted cylinders) and the
  // gap between it and the surface under its centre; +inf when nothing is below.
  double object_bottom(int id) const;
  double gap_below(int id, SurfaceBelow* below = nullptr) const;

  // Steps whose Bullet step was skipped because the scene was quiet (PhysicsConfig::skip_quiet).
  std::int64_t skipped_step_count() const { return skipped_steps_; }
  // Steps taken inside free-step groups (PhysicsConfig::free_step_factor), the Bullet steps of N dt included.
  std::int64_t grouped_step_count() const { return grouped_steps_; }

  // Physics faults counted so far (docs/physics.md#physics-faults); faulted(): a fatal one
  // happened and the run cannot go on.
  const PhysicsFaults& faults() const { return faults_; }
  bool faulted() const { return faults_.fatal; }
  // "object 3 (dip) and table", "robot link lwr_link_4 and floor": the bodies of a record.
  std::string fault_bodies(const PhysicsFaultRecord& r) const;
  // "penetration at step 12 (t = 0.012 s): 0.021 m, object 1 (place) and object 2 (place)".
  std::string describe_fault(PhysicsFaultKind k) const;
  // One entry per kind that occurred (result.json, teach.json).
  std::vector<PhysicsFaultEntry> fault_report() const;

  // FNV-1a over the bits of time, joint positions/velocities and every object's pose/velocity.
  std::uint64_t state_hash() const;

  btMultiBodyDynamicsWorld& bullet();
  btMultiBody& multibody();

  struct Object;  // internal

 private:
  void step_physics();  // step() without the observer
  void run_after_step();  // the after-step rules, in order
  void build_static();
  void build_room();  // the table's legs and the floor
  btCollisionObject* add_static_box(const Eigen::Vector3d& half, const Eigen::Vector3d& centre, double friction, BodyKind kind);
  btCollisionObject* add_static_box(const Eigen::Vector3d& half, const Eigen::Isometry3d& X_world_box, double friction, BodyKind kind);
  void build_robot();
  void read_state();
  void collect_contacts();
  void check_faults();  // after a real step: non-finite state, energy, escaped objects
  void note_fault(PhysicsFaultKind k, double value, BodyKind a = BodyKind::None, int id_a = -1,
                  BodyKind b = BodyKind::None, int id_b = -1);
  bool solver_free() const;  // PhysicsConfig::free_solver_iterations applies to this step
  // Free-step groups (PhysicsConfig::free_step_factor, world_step.cpp, "free steps"): one step of the
  // group (true: done, the Bullet step is still to come), the motor caps for a Bullet step of h.
  bool group_step();
  void set_step_caps(double h);
  void servo_fingers();  // the finger motors' targets while opening or locked (world_gripper.cpp)
  void cancel_group();
  // Grasp lock (PhysicsConfig::grasp_lock): a settled grasp that touches nothing else is held by
  // one fixed constraint instead of the pads' contacts, until anything else touches the object.
  void update_grasp_lock();
  void release_grasp_lock();
  bool grasp_lock_candidate(int id, const btCollisionObject* body) const;
  bool grasp_lock_overloaded() const;
  void object_position_speed(const Object& o, int* id, int* class_index, Eigen::Vector3d* p, double* speed) const;
  void object_pose(const Object& o, int* id, int* class_index, Eigen::Isometry3d* X_world_object) const;
  Eigen::Isometry3d X_world_object_of(const Object& o) const;
  ObjectState state_of(const Object& o) const;
  // Quiet-time skipping (world_step.cpp, "quiet time"): whether this step may skip Bullet, and the
  // bookkeeping after a real step.
  bool skip_if_quiet();
  void note_quiet_after_step();
  void mix_input(const Eigen::Vector3d& v);

  CellConfig scenario_;
  ersa::robot::RobotModel model_;
  BodyTree tree_;
  struct Bullet;
  std::unique_ptr<Bullet> bt_;
  ArmDynamics dyn_;
  ArmController arm_;
  GripperConfig gripper_cfg_;
  bool gripper_closed_ = false;
  bool friction_on_ = false;

  double time_ = 0.0;
  std::function<void(const World&)> step_observer_;
  struct AfterStep {
    int handle;
    std::function<void(World&)> rule;
  };
  std::vector<AfterStep> after_step_;
  int next_after_step_ = 1;
  std::int64_t steps_ = 0;
  Eigen::Isometry3d X_world_base_ = Eigen::Isometry3d::Identity();
  std::vector<int> arm_body_;      // body index of arm joint i
  std::vector<int> finger_body_;   // body indices of the two fingers
  int flange_body_ = -1;
  Eigen::Isometry3d X_flangebody_flange_ = Eigen::Isometry3d::Identity();
  Vector7d q_ = Vector7d::Zero(), qd_ = Vector7d::Zero(), tau_ = Vector7d::Zero();
  Eigen::Vector3d ext_force_ = Eigen::Vector3d::Zero(), ext_torque_ = Eigen::Vector3d::Zero();
  std::vector<std::unique_ptr<Object>> objects_;
  int next_object_id_ = 1;
  std::vector<ContactEvent> contacts_;
  PhysicsFaults faults_;
  std::int64_t fault_step_mark_[kPhysicsFaultKinds] = {-1, -1, -1, -1, -1};  // count once per step
  bool robot_near_ = true;  // a moving robot link had a contact manifold in the last step
  // The free-step group in progress: steps taken, the state at its start, the inputs' sums.
  int group_n_ = 0;
  Vector7d group_q0_ = Vector7d::Zero(), group_qd0_ = Vector7d::Zero(), tau_sum_ = Vector7d::Zero();
  Eigen::Isometry3d group_X_tcp_locked_ = Eigen::Isometry3d::Identity();  // the locked object in the TCP frame at the group's start
  Eigen::Vector3d force_sum_ = Eigen::Vector3d::Zero(), torque_sum_ = Eigen::Vector3d::Zero();
  std::int64_t grouped_steps_ = 0;
  // Quiet time: consecutive quiet real steps, whether the last step was skipped, the hash of the
  // inputs of the first skipped step and of the inputs given since the last step.
  std::int64_t quiet_steps_ = 0, skipped_steps_ = 0;
  bool skipping_ = false;
  std::uint64_t skip_inputs_ = 0, inputs_ = 0;
};

template <class F>
void World::for_each_object(F&& f) const {
  for (const auto& o : objects_) {
    int id;
    int class_index;
    Eigen::Vector3d p;
    double speed;
    object_position_speed(*o, &id, &class_index, &p, &speed);
    f(id, class_index, p, speed);
  }
}

template <class F>
void World::for_each_object_pose(F&& f) const {
  for (const auto& o : objects_) {
    int id, class_index;
    Eigen::Isometry3d X;
    object_pose(*o, &id, &class_index, &X);
    f(id, class_index, X);
  }
}

}  // namespace world
