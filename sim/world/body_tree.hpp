// The robot as Bullet needs it: a tree of moving bodies, each the merge of a link and all links
// attached to it by fixed joints (gripper housing, camera and TCP frame merge into link 7).
// Built from the robot model (sim/robot), which read the URDF.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "ersa/expected.hpp"
#include "robot/robot_model.hpp"

namespace world {

struct Primitive {
  enum class Type { Box, Cylinder, Sphere };
  Type type = Type::Box;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // box: full extents; cylinder: radius, length, 0; sphere: radius
  Eigen::Isometry3d X_body_shape = Eigen::Isometry3d::Identity();
  std::string name;                                // URDF collision name ("pad" marks gripper pads)
};

struct TreeBody {
  std::string name;             // the URDF link that carries the joint
  int parent = -1;              // index into BodyTree::bodies; -1 is the fixed base
  enum class Joint { Revolute, Prismatic } joint = Joint::Revolute;
  std::string joint_name;
  Eigen::Isometry3d X_parent_joint = Eigen::Isometry3d::Identity();  // in the parent body's frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();                    // in this body's frame
  double lower = 0, upper = 0, velocity = 0, effort = 0, friction = 0;
  double mass = 0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();                      // in this body's frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();                  // about com, body axes
  std::vector<Primitive> shapes;
  std::vector<std::pair<std::string, Eigen::Isometry3d>> frames;      // merged links: X_body_link
};

struct BodyTree {
  TreeBody base;                // joint fields unused
  std::vector<TreeBody> bodies; // parents before children
  int find_body(const std::string& name) const;
  // The body carrying URDF link `link` (also merged links), with X_body_link; false if absent.
  bool find_frame(const std::string& link, int* body, Eigen::Isometry3d* X_body_link) const;
};

ersa::Expected<BodyTree> build_body_tree(const ersa::robot::RobotModel& model);

}  // namespace world
