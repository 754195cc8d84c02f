// The immutable description of the cell the world simulates (Drake-style config structs; defaults
// are the study cell of the paper, docs/formats/scenario.md). Every field is declared once in describe() (name,
// unit, range, doc; ersa/fields.hpp); scenario_yaml.hpp reads and writes them from that.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ersa/fields.hpp"
#include "ersa/object_class.hpp"
#include "world/fixture.hpp"

namespace world {


// A rigid transform given as translation and roll-pitch-yaw (radians, R = Rz(yaw) Ry(pitch) Rx(roll)).
struct PoseConfig {
  Vec3 xyz{0.0, 0.0, 0.0};
  Vec3 rpy{0.0, 0.0, 0.0};
  bool operator==(const PoseConfig&) const = default;
  template <class V>
  void describe(V& v) {
    v("xyz", xyz, {.unit = "m", .doc = "translation"});
    v("rpy", rpy, {.unit = "rad", .doc = "roll, pitch, yaw: R = Rz(yaw) Ry(pitch) Rx(roll)"});
  }
};

struct TableConfig {
  Vec2 center{0.30, -0.05};     // xy of the table top's centre in the world frame
  Vec2 size{1.0, 1.2};          // extent along x and y
  double thickness = 0.05;      // the top surface is at z = 0 (world origin on the table top)
  double friction = 0.5;
  Rgb colour{0.75, 0.70, 0.62};
  // The room: the slab stands on four legs at its corners, the floor at their foot.
  double height = 0.72;         // m from the floor to the table top (the floor is at z = -height)
  double leg_width = 0.05;      // m, square legs inset by nothing from the slab's corners
  double floor_friction = 0.5;
  Rgb floor_colour{0.45, 0.45, 0.47};
  bool operator==(const TableConfig&) const = default;
  template <class V>
  void describe(V& v) {
    v("center", center, {.unit = "m", .doc = "xy of the table top's centre in the world frame"});
    v("size", size, {.unit = "m", .min = 0, .min_open = true, .doc = "extent along x and y"});
    v("thickness", thickness, {.unit = "m", .min = 0, .min_open = true, .doc = "slab thickness (the top is at z = 0)"});
    v("friction", friction, {.min = 0, .doc = "Coulomb friction of the top"});
    v("colour", colour, {.min = 0, .max = 1, .doc = "RGB"});
    v("height", height, {.unit = "m", .min = 0, .min_open = true, .max = 5, .doc = "from the floor to the table top (the floor is at z = -height)"});
    v("leg_width", leg_width, {.unit = "m", .min = 0, .min_open = true, .doc = "square legs at the slab's corners"});
    v("floor_friction", floor_friction, {.min = 0, .doc = "Coulomb friction of the floor"});
    v("floor_colour", floor_colour, {.min = 0, .max = 1, .doc = "RGB of the floor"});
  }
};

struct RobotConfig {
  // Relative paths are resolved against the repository's assets/ directory.
  std::string urdf = "robot/lwr4_2f85.urdf";
  PoseConfig base;
  // Start configuration of the 7 arm joints (radians): elbow up, gripper pointing down.
  std::vector<double> initial_q{0.0, 0.5, 0.0, -1.4, 0.0, 1.24, 0.0};
  double pad_friction = 1.5;
  double link_friction = 0.5;
  double grip_force = 30.0;      // N, the closing force cap (20-40 N works)
  double finger_speed = 0.05;    // m/s per finger, within the 2F-85's 20-150 mm/s (closing speed)
  bool operator==(const RobotConfig&) const = default;
  template <class V>
  void describe(V& v) {
    v("urdf", urdf, {.doc = "robot URDF; relative paths are taken from the data directory's assets/"});
    v("base", base, {.doc = "X_world_base"});
    v("initial_q", initial_q, {.unit = "rad", .doc = "start configuration of the 7 arm joints"});
    v("pad_friction", pad_friction, {.min = 0, .doc = "friction of the gripper pads"});
    v("link_friction", link_friction, {.min = 0, .doc = "friction of the other robot links"});
    v("grip_force", grip_force, {.unit = "N", .min = 1, .max = 235, .doc = "closing force cap (2F-85: 20-235 N)"});
    v("finger_speed", finger_speed, {.unit = "m/s", .min = 0, .min_open = true, .max = 0.15, .doc = "closing speed per finger"});
  }
};

// The object classes' description is the one every layer shares (ersa/object_class.hpp).
using Shape = ersa::ObjectShape;
using SymmetryConfig = ersa::ObjectSymmetry;
// A class of the cell: its description, and the name of the task's role for its objects (the
// task defines the role, sim/task/roles.hpp; the world does not read it).
struct ObjectClassConfig : ersa::ObjectClass {
  std::string role = "place";
  bool operator==(const ObjectClassConfig&) const = default;
  template <class V>
  void describe(V& v) {
    ersa::ObjectClass::describe(v, [this](V& vv) { vv("role", role, {.doc = "name of the task's role for objects of this class (scenario `roles`)"}); });
  }
};

struct PhysicsConfig {
  double dt = 1e-3;
  int solver_iterations = 50;
  double erp2 = 0.2;
  double friction_erp = 0.2;
  double collision_margin = 0.001;
  double restitution = 0.0;
  // m: rolling and spinning resistance of the objects (Bullet rolling/spinning friction). Without
  // it a cylinder set down a fraction of a degree off vertical wobbles on its rim for seconds.
  double rolling_friction = 0.002;
  double spinning_friction = 0.002;
  bool warm_starting = true;
  bool friction_anchors = true;
  Vec3 gravity{0.0, 0.0, -9.81};
  // Speed settings (docs/performance.md), on by default: they give the same outcomes as the
  // reference stepping (proof there). The reference stepping (every step a full Bullet step of dt
  // with solver_iterations) is object_sleeping false, skip_quiet false, solver_residual 0,
  // free_solver_iterations 0, free_step_factor 1 (world::use_reference_stepping; it also sets grasp_lock false).
  // Bullet's deactivation for objects at rest: below both speeds for Bullet's 2 s they sleep
  // (drop out of the solver) until something touches them.
  bool object_sleeping = true;
  double sleep_linear_speed = 0.005;   // m/s
  double sleep_angular_speed = 0.05;   // rad/s
  // Skip the Bullet step while the scene is at rest and its inputs do not change: every joint
  // slower than quiet_joint_speed (rad/s or m/s) and every object asleep (or, without
  // object_sleeping, slower than quiet_object_speed) for quiet_time, the arm holding or guiding,
  // and the torques and forces of this step bit-identical to those of the first skipped step.
  bool skip_quiet = true;
  double quiet_joint_speed = 1e-3;
  double quiet_object_speed = 1e-3;    // m/s (and rad/s for the spin)
  double quiet_time = 0.1;             // s
  // Physics faults (docs/physics.md#physics-faults): beyond these the state is garbage.
  double fault_penetration = 0.01;     // m: two bodies overlapping deeper than this
  double fault_energy = 50.0;          // J/kg: an object's kinetic energy per kg (50 J/kg = 10 m/s)
  double fault_joint_speed = 20.0;     // rad/s: an arm joint faster than this (the LWR IV does < 2)
  double fault_escape_distance = 10.0; // m from the robot base, or below the floor
  // Solver effort (docs/performance.md). solver_residual: the sequential-impulse solver
  // stops iterating once an iteration's sum of squared impulse changes falls below it (Bullet's
  // leastSquaresResidualThreshold; 0 = always solver_iterations). free_solver_iterations: the
  // iteration cap of a step in which no robot link is near anything (no Bullet contact manifold
  // with a moving robot link in the previous step); 0 = solver_iterations.
  // free_step_factor N > 1: from a free step on (as above), Bullet takes
  // one step of N dt every N steps; the controllers and every input still run each dt (their
  // torques and forces are averaged over the N), and the joint state in between is predicted
  // from the velocities. 1 = every Bullet step is dt.
  double solver_residual = 1e-10;      // (N s)^2
  int free_solver_iterations = 10;
  int free_step_factor = 2;
  // Grasp lock (docs/physics.md#grasp-lock): a grasp settled for grasp_lock_delay (both pads on
  // one object, the fingers stopped) in which neither the robot nor the object touches anything
  // else is held by one fixed constraint instead of the pads' contacts, until anything else
  // touches the object, the gripper opens, or the load passes grasp_lock_load of what the pads'
  // friction could carry. On by default (docs/performance.md): its paired study (40 persons,
  // shipped stepping with and without it) gives every person the same outcome in half the
  // teaching time, and every physics acceptance test passes with it. It carries its object's
  // weight only and acts without a spring (docs/physics.md#grasp-lock, world_gripper.cpp).
  bool grasp_lock = true;
  double grasp_lock_delay = 0.1;       // s
  double grasp_lock_load = 0.5;        // fraction of the pads' friction capacity
  bool operator==(const PhysicsConfig&) const = default;
  template <class V>
  void describe(V& v) {
    v("dt", dt, {.unit = "s", .min = 1e-5, .max = 0.01, .doc = "fixed physics step"});
    v("solver_iterations", solver_iterations, {.min = 1, .max = 1000, .doc = "Bullet sequential-impulse iterations per step"});
    v("erp2", erp2, {.min = 0, .max = 1, .doc = "contact error reduction (Bullet erp2)"});
    v("friction_erp", friction_erp, {.min = 0, .max = 1, .doc = "friction error reduction"});
    v("collision_margin", collision_margin, {.unit = "m", .min = 0, .min_open = true, .max = 0.01, .doc = "Bullet collision margin (its 0.04 m default is far too large for a gripper)"});
    v("restitution", restitution, {.min = 0, .max = 1, .doc = "coefficient of restitution"});
    v("rolling_friction", rolling_friction, {.unit = "m", .min = 0, .doc = "rolling resistance of the objects (without it a set-down cylinder wobbles for seconds)"});
    v("spinning_friction", spinning_friction, {.unit = "m", .min = 0, .doc = "spinning resistance of the objects"});
    v("warm_starting", warm_starting, {.doc = "Bullet solver warm starting"});
    v("friction_anchors", friction_anchors, {.doc = "Bullet friction anchors"});
    v("gravity", gravity, {.unit = "m/s^2", .min = -100, .max = 100, .doc = "gravity in the world frame"});
    v("object_sleeping", object_sleeping, {.doc = "Bullet deactivation: objects at rest below both speeds for 2 s sleep until touched (speed; false = the reference stepping)"});
    v("sleep_linear_speed", sleep_linear_speed, {.unit = "m/s", .min = 0, .doc = "sleeping: linear speed threshold"});
    v("sleep_angular_speed", sleep_angular_speed, {.unit = "rad/s", .min = 0, .doc = "sleeping: angular speed threshold"});
    v("skip_quiet", skip_quiet, {.doc = "skip the Bullet step while the scene rests and its inputs do not change (speed; false = the reference stepping)"});
    v("quiet_joint_speed", quiet_joint_speed, {.min = 0, .doc = "quiet: every joint slower than this (rad/s or m/s)"});
    v("quiet_object_speed", quiet_object_speed, {.unit = "m/s", .min = 0, .doc = "quiet: every object slower than this (without sleeping)"});
    v("quiet_time", quiet_time, {.unit = "s", .min = 0, .doc = "quiet for this long before steps are skipped"});
    v("fault_penetration", fault_penetration, {.unit = "m", .min = 0.001, .max = 1, .doc = "physics fault: two bodies overlapping deeper than this (counted; docs/physics.md#physics-faults)"});
    v("fault_energy", fault_energy, {.unit = "J/kg", .min = 1, .max = 1e6, .doc = "physics fault (fatal): an object's kinetic energy per kg above this (50 J/kg = 10 m/s)"});
    v("fault_joint_speed", fault_joint_speed, {.unit = "rad/s", .min = 1, .max = 1e4, .doc = "physics fault (fatal): an arm joint faster than this"});
    v("fault_escape_distance", fault_escape_distance, {.unit = "m", .min = 1, .max = 1000, .doc = "physics fault: an object farther than this from the robot base, or below the floor (counted)"});
    v("solver_residual", solver_residual, {.unit = "(N s)^2", .min = 0, .doc = "solver stops iterating once an iteration's sum of squared impulse changes is below this (Bullet leastSquaresResidualThreshold; 0 = always solver_iterations, the reference stepping; speed)"});
    v("free_solver_iterations", free_solver_iterations, {.min = 0, .max = 1000, .doc = "solver iterations of a step in which no moving robot link is near anything (no contact manifold in the previous step); 0 = solver_iterations, the reference stepping (speed)"});
    v("free_step_factor", free_step_factor, {.min = 1, .max = 4, .doc = "in free steps Bullet takes one step of this many dt every this many steps (controllers and inputs still every dt, averaged); 1 = always dt, the reference stepping (speed)"});
    v("grasp_lock", grasp_lock, {.doc = "a settled grasp that touches nothing else is held by one fixed constraint instead of the pads' contacts until anything else touches the object (speed; false = the reference stepping)"});
    v("grasp_lock_delay", grasp_lock_delay, {.unit = "s", .min = 0, .max = 10, .doc = "grasp lock: the grasp must have settled (both pads on one object, fingers stopped, nothing else touching) this long"});
    v("grasp_lock_load", grasp_lock_load, {.min = 0, .min_open = true, .max = 1, .doc = "grasp lock: ends when its force or its torque about the squeeze axis passes this fraction of what the pads' friction could carry"});
  }
};

// A camera on a robot link: pose is X_link_camera.
struct CameraMount {
  std::string link;
  PoseConfig pose;
  bool operator==(const CameraMount&) const = default;
  template <class V>
  void describe(V& v) {
    v("link", link, {.required = true, .doc = "robot link the camera is fixed to"});
    v("pose", pose, {.doc = "X_link_camera"});
  }
};

struct CameraConfig {
  std::string name;
  int width = 640;
  int height = 480;
  double fx = 382.6, fy = 382.6, cx = 319.0, cy = 246.3;
  // Exactly one of: a fixed world pose, or a mount on a robot link.
  std::optional<PoseConfig> pose;
  std::optional<CameraMount> mount;
  bool operator==(const CameraConfig&) const = default;
  template <class V>
  void describe(V& v) {
    v("name", name, {.required = true, .doc = "camera name (study, top, wrist, ...)"});
    v("width", width, {.unit = "px", .min = 1, .max = 8192, .doc = "image width"});
    v("height", height, {.unit = "px", .min = 1, .max = 8192, .doc = "image height"});
    v("fx", fx, {.unit = "px", .min = 0, .min_open = true, .doc = "focal length x"});
    v("fy", fy, {.unit = "px", .min = 0, .min_open = true, .doc = "focal length y"});
    v("cx", cx, {.unit = "px", .doc = "principal point x"});
    v("cy", cy, {.unit = "px", .doc = "principal point y"});
    v("pose", pose, {.doc = "X_world_camera of a fixed camera (optical frame: z forward, x right, y down)"});
    v("mount", mount, {.doc = "or: the link the camera is mounted on"});
  }
};

// The cell: everything the world simulates (the task above it, sim/task/scenario.hpp, adds what
// is done in it). Defaults are the study cell of the paper.
struct CellConfig {
  int version = 1;
  std::string name = "dip_or_place";
  std::uint64_t random_seed = 0;
  TableConfig table;
  RobotConfig robot;
  std::vector<FixtureConfig> fixtures = default_fixtures();
  std::vector<ObjectClassConfig> object_classes = default_object_classes();
  PhysicsConfig physics;
  std::vector<CameraConfig> cameras;
  bool operator==(const CellConfig&) const = default;
  // The fields in the order of the file; the task's sections (task::Scenario) follow `extra`.
  template <class V, class Extra>
  void describe(V& v, Extra&& extra) {
    v("version", version, {.min = 1, .max = 1, .doc = "format version"});
    v("name", name, {.doc = "scenario name (the reference program scenarios/programs/NAME.json)"});
    v("random_seed", random_seed, {.doc = "seed of the scenario's random streams"});
    v("table", table, {.doc = "the table"});
    v("robot", robot, {.doc = "the robot and gripper"});
    v("fixtures", fixtures, {.doc = "the named fixed parts of the cell (areas, containers, rows of marks)"});
    v("object_classes", object_classes, {.doc = "the kinds of object"});
    extra(v);
    v("physics", physics, {.doc = "Bullet settings"});
    v("cameras", cameras, {.doc = "extra or replaced cameras (the built-in study, top and wrist cameras otherwise)"});
  }
  template <class V>
  void describe(V& v) {
    describe(v, [](V&) {});
  }

  static std::vector<FixtureConfig> default_fixtures();
  static std::vector<ObjectClassConfig> default_object_classes();
  const ObjectClassConfig* find_class(const std::string& name) const;
  const FixtureConfig* find_fixture(const std::string& name) const;
  // The fixture or a std::out_of_range naming it (for code that checked the scenario already).
  const FixtureConfig& fixture(const std::string& name) const;
  FixtureConfig& fixture(const std::string& name);
};

std::string to_string(Shape s);

// Absolute path of the robot URDF (relative paths are taken from <repo>/assets).
std::string resolve_urdf_path(const CellConfig& s);

}  // namespace world
