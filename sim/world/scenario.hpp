// The immutable description of a study cell (Drake-style config structs; defaults are the study
// cell of the paper as laid out in DESIGN.md). Loaded from YAML by scenario_yaml.hpp.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace world {

using Vec2 = std::array<double, 2>;
using Vec3 = std::array<double, 3>;
using Rgb = std::array<double, 3>;

// A rigid transform given as translation and roll-pitch-yaw (radians, R = Rz(yaw) Ry(pitch) Rx(roll)).
struct PoseConfig {
  Vec3 xyz{0.0, 0.0, 0.0};
  Vec3 rpy{0.0, 0.0, 0.0};
  bool operator==(const PoseConfig&) const = default;
};

struct TableConfig {
  Vec2 center{0.30, -0.05};     // xy of the table top's centre in the world frame
  Vec2 size{1.0, 1.2};          // extent along x and y
  double thickness = 0.05;      // the top surface is at z = 0 (world origin on the table top)
  double friction = 0.5;
  Rgb colour{0.75, 0.70, 0.62};
  bool operator==(const TableConfig&) const = default;
};

struct RobotConfig {
  // Relative paths are resolved against the repository's assets/ directory.
  std::string urdf = "robot/lwr4_2f85.urdf";
  PoseConfig base;
  // Start configuration of the 7 arm joints (radians): elbow up, gripper pointing down.
  std::vector<double> initial_q{0.0, 0.5, 0.0, -1.4, 0.0, 1.24, 0.0};
  double pad_friction = 1.5;
  double link_friction = 0.5;
  double grip_force = 30.0;      // N, the closing force cap (FACTS: 20-40 N works)
  double finger_speed = 0.05;    // m/s per finger, within the 2F-85's 20-150 mm/s (closing speed)
  bool operator==(const RobotConfig&) const = default;
};

struct RectangleConfig {
  Vec2 center{0.50, 0.05};
  Vec2 size{0.16, 0.12};
  Rgb colour{0.05, 0.05, 0.05};
  bool operator==(const RectangleConfig&) const = default;
};

struct ContainerConfig {
  Vec2 center{0.35, 0.40};
  Vec2 inner_size{0.14, 0.14};
  double rim_height = 0.10;      // top of the walls above the table
  double wall_thickness = 0.01;
  double bottom_thickness = 0.01;
  double dip_depth = 0.03;       // how far below the rim an object's bottom must go to count as dipped
  Rgb colour{0.10, 0.65, 0.20};
  bool operator==(const ContainerConfig&) const = default;
};

struct CrossesConfig {
  // Listed from right to left (the operator's right is +y): index 0 is the rightmost cross.
  std::vector<Vec2> positions{{0.30, -0.30}, {0.30, -0.40}, {0.30, -0.50}, {0.30, -0.60}};
  double size = 0.05;            // arm length of the cross
  double line_width = 0.005;
  std::vector<int> occupied;     // indices of crosses that carry a place-class object at the start
  std::string occupied_class = "place";
  Rgb colour{0.05, 0.05, 0.05};
  bool operator==(const CrossesConfig&) const = default;
};

enum class Shape { Box, Cylinder };
enum class Role { Dip, Place };

// Yaw symmetry of a class: a cube looks the same every 90 deg, a cylinder at every angle.
struct SymmetryConfig {
  bool continuous = false;
  double period = 2.0 * 3.14159265358979323846;  // radians, used when not continuous
  bool operator==(const SymmetryConfig&) const = default;
};

struct ObjectClassConfig {
  std::string name;
  Role role = Role::Place;
  Shape shape = Shape::Box;
  // Box: full extents x, y, z. Cylinder: diameter, height (axis along z).
  std::vector<double> size{0.04, 0.04, 0.04};
  double mass = 0.06;
  Rgb colour{0.1, 0.2, 0.9};
  double friction = 0.8;
  SymmetryConfig symmetry;
  bool operator==(const ObjectClassConfig&) const = default;

  double height() const { return shape == Shape::Box ? size[2] : size[1]; }
  // Radius of the circle that encloses the footprint (for "inside the rectangle" checks).
  double footprint_radius() const;
};

struct ArrivalsConfig {
  enum class Mode { List, Random };
  Mode mode = Mode::List;
  std::vector<std::string> sequence{"dip", "place", "dip", "place"};  // Mode::List
  std::uint64_t seed = 1;        // Mode::Random: classes drawn uniformly from the object classes
  int count = 4;                 // Mode::Random
  Vec2 position_range{0.02, 0.02};  // half-widths of the uniform offset from the rectangle centre
  Vec2 yaw_range{-0.3, 0.3};        // radians
  double first_delay = 0.5;      // s after the start until the first object appears
  double delay = 1.0;            // s the rectangle must have been clear before the next object
  bool operator==(const ArrivalsConfig&) const = default;
};

struct AttendantConfig {
  bool remove_returned_dip = true;  // take a dip object away once it was put back and released
  double gripper_clear_distance = 0.08;  // m from the TCP to the object before it is taken away
  double lift_height = 0.02;     // an object counts as picked once it rose this far above its rest
  double settle_time = 0.3;      // s the returned object must rest before it is taken away
  double rest_speed = 0.005;     // m/s below which an object counts as at rest
  bool operator==(const AttendantConfig&) const = default;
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
  // Quiet-time settings (docs/performance.md); off = every step is a full Bullet step.
  // Bullet's deactivation for objects at rest: below both speeds for Bullet's 2 s they sleep
  // (drop out of the solver) until something touches them.
  bool object_sleeping = false;
  double sleep_linear_speed = 0.005;   // m/s
  double sleep_angular_speed = 0.05;   // rad/s
  // Skip the Bullet step while the scene is at rest and its inputs do not change: every joint
  // slower than quiet_joint_speed (rad/s or m/s) and every object asleep (or, without
  // object_sleeping, slower than quiet_object_speed) for quiet_time, the arm holding or guiding,
  // and the torques and forces of this step bit-identical to those of the first skipped step.
  bool skip_quiet = false;
  double quiet_joint_speed = 1e-3;
  double quiet_object_speed = 1e-3;    // m/s (and rad/s for the spin)
  double quiet_time = 0.1;             // s
  bool operator==(const PhysicsConfig&) const = default;
};

struct CameraConfig {
  std::string name;
  int width = 640;
  int height = 480;
  double fx = 382.6, fy = 382.6, cx = 319.0, cy = 246.3;
  // Exactly one of: a fixed world pose, or a mount on a robot link (pose relative to that link).
  std::optional<PoseConfig> pose;
  std::string mount_link;        // non-empty: mounted; pose_in_link is X_link_camera
  PoseConfig pose_in_link;
  bool operator==(const CameraConfig&) const = default;
};

struct Scenario {
  int version = 1;
  std::string name = "dip_or_place";
  std::uint64_t random_seed = 0;
  TableConfig table;
  RobotConfig robot;
  RectangleConfig arrival_rectangle;
  ContainerConfig container;
  CrossesConfig crosses;
  std::vector<ObjectClassConfig> object_classes = default_object_classes();
  ArrivalsConfig arrivals;
  AttendantConfig attendant;
  PhysicsConfig physics;
  std::vector<CameraConfig> cameras;
  bool operator==(const Scenario&) const = default;

  static std::vector<ObjectClassConfig> default_object_classes();
  const ObjectClassConfig* find_class(const std::string& name) const;
};

std::string to_string(Shape s);
std::string to_string(Role r);

// Absolute path of the robot URDF (relative paths are taken from <repo>/assets).
std::string resolve_urdf_path(const Scenario& s);

}  // namespace world
