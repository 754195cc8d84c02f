#include "world/body_tree.hpp"

#include <functional>

namespace world {
namespace {

using ersa::robot::Geometry;
using ersa::robot::JointType;
using ersa::robot::Link;

// Adds a link's inertia and shapes (given in the link frame) to a body, X_body_link apart.
void merge_into(TreeBody& b, const Link& l, const Eigen::Isometry3d& X_body_link) {
  if (l.inertial && l.inertial->mass > 0) {
    const auto& in = *l.inertial;
    const Eigen::Matrix3d R = X_body_link.linear();
    const Eigen::Matrix3d I_body = R * in.I_com_link * R.transpose();
    const Eigen::Vector3d c = X_body_link * in.p_link_com;
    const double m_new = b.mass + in.mass;
    const Eigen::Vector3d com_new = (b.mass * b.com + in.mass * c) / m_new;
    // Parallel axis theorem: both parts moved to the new centre of mass.
    auto shift = [](double m, const Eigen::Vector3d& d) {
      return Eigen::Matrix3d(m * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose()));
    };
    b.inertia = b.inertia + shift(b.mass, b.com - com_new) + I_body + shift(in.mass, c - com_new);
    b.mass = m_new;
    b.com = com_new;
  }
  for (const auto& c : l.collisions) {
    Primitive p;
    p.name = c.name;
    p.X_body_shape = X_body_link * c.X_link_geometry;
    switch (c.geometry.type) {
      case Geometry::Type::box:
        p.type = Primitive::Type::Box;
        p.size = c.geometry.box_size;
        break;
      case Geometry::Type::cylinder:
        p.type = Primitive::Type::Cylinder;
        p.size = Eigen::Vector3d(c.geometry.radius, c.geometry.length, 0);
        break;
      case Geometry::Type::sphere:
        p.type = Primitive::Type::Sphere;
        p.size = Eigen::Vector3d(c.geometry.radius, 0, 0);
        break;
      default:
        continue;  // collision meshes are not used: primitives keep contacts cheap and stable
    }
    b.shapes.push_back(p);
  }
  b.frames.emplace_back(l.name, X_body_link);
}

}  // namespace

int BodyTree::find_body(const std::string& name) const {
  for (std::size_t i = 0; i < bodies.size(); ++i)
    if (bodies[i].name == name) return int(i);
  return -2;
}

bool BodyTree::find_frame(const std::string& link, int* body, Eigen::Isometry3d* X) const {
  for (const auto& f : base.frames)
    if (f.first == link) { *body = -1; *X = f.second; return true; }
  for (std::size_t i = 0; i < bodies.size(); ++i)
    for (const auto& f : bodies[i].frames)
      if (f.first == link) { *body = int(i); *X = f.second; return true; }
  return false;
}

ersa::Expected<BodyTree> build_body_tree(const ersa::robot::RobotModel& model) {
  const auto& links = model.links();
  const auto& joints = model.joints();
  BodyTree tree;
  const int root = model.base_link() >= 0 ? model.base_link() : 0;
  tree.base.name = links[root].name;
  std::string err;
  std::function<void(int, int, const Eigen::Isometry3d&)> walk = [&](int li, int body, const Eigen::Isometry3d& X_body_link) {
    merge_into(body < 0 ? tree.base : tree.bodies[body], links[li], X_body_link);
    for (int ji : links[li].child_joints) {
      const auto& j = joints[ji];
      if (j.type == JointType::fixed) {
        walk(j.child_link, body, X_body_link * j.X_parent_joint);
        continue;
      }
      if (j.type != JointType::revolute && j.type != JointType::prismatic && j.type != JointType::continuous) {
        err = model.source_path() + ": joint '" + j.name + "': only fixed, revolute, continuous and prismatic joints are supported";
        continue;
      }
      TreeBody nb;
      nb.name = links[j.child_link].name;
      nb.parent = body;
      nb.joint = j.type == JointType::prismatic ? TreeBody::Joint::Prismatic : TreeBody::Joint::Revolute;
      nb.joint_name = j.name;
      nb.X_parent_joint = X_body_link * j.X_parent_joint;
      nb.axis = j.axis.normalized();
      nb.lower = j.lower;
      nb.upper = j.upper;
      if (j.type == JointType::continuous) nb.lower = nb.upper = 0;  // no limit
      nb.velocity = j.velocity;
      nb.effort = j.effort;
      nb.friction = j.friction;
      tree.bodies.push_back(nb);
      walk(j.child_link, int(tree.bodies.size()) - 1, Eigen::Isometry3d::Identity());
    }
  };
  walk(root, -1, Eigen::Isometry3d::Identity());
  if (!err.empty()) return ersa::make_error(err);
  return tree;
}

}  // namespace world
