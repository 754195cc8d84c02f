#include "robot/robot_model.hpp"
#include "data/data_dir.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <deque>
#include <filesystem>
#include <fstream>
#include <kdl/chain.hpp>
#include <kdl/frames.hpp>
#include <kdl/rigidbodyinertia.hpp>
#include <map>
#include <mutex>
#include <sstream>

namespace ersa::robot {

std::string default_robot_urdf_path() {
  return ersa::data::path("assets/robot/lwr4_2f85.urdf");
}

Eigen::Isometry3d joint_transform(const Joint& joint, double q) {
  switch (joint.type) {
    case JointType::revolute:
    case JointType::continuous:
      return joint.X_parent_joint * Eigen::AngleAxisd(q, joint.axis);
    case JointType::prismatic:
      return joint.X_parent_joint * Eigen::Translation3d(q * joint.axis);
    default:
      return joint.X_parent_joint;
  }
}

int RobotModel::link_index(const std::string& name) const {
  for (size_t i = 0; i < links_.size(); ++i)
    if (links_[i].name == name) return static_cast<int>(i);
  return -1;
}

int RobotModel::joint_index(const std::string& name) const {
  for (size_t i = 0; i < joints_.size(); ++i)
    if (joints_[i].name == name) return static_cast<int>(i);
  return -1;
}

namespace {

// urdfdom reports parse errors through console_bridge only; collect them for our message.
class CollectingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      if (!text_.empty()) text_ += "; ";
      text_ += text;
    }
  }
  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

std::mutex& console_mutex() {
  static std::mutex m;
  return m;
}

Eigen::Isometry3d to_eigen(const urdf::Pose& p) {
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return X;
}

KDL::Frame to_kdl(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d& R = X.linear();
  return KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0),
                                  R(2, 1), R(2, 2)),
                    KDL::Vector(X.translation().x(), X.translation().y(), X.translation().z()));
}

KDL::Vector to_kdl(const Eigen::Vector3d& v) { return KDL::Vector(v.x(), v.y(), v.z()); }

}  // namespace

// Builds a RobotModel from a parsed urdfdom model (friend of RobotModel).
class RobotModelBuilder {
 public:
  RobotModelBuilder(std::string path, const RobotModelConfig& config) : path_(std::move(path)), config_(config) {}

  RobotModel build(const urdf::ModelInterface& urdf) {
    RobotModel m;
    m.source_path_ = path_;
    m.name_ = urdf.getName();
    base_dir_ = std::filesystem::absolute(std::filesystem::path(path_)).parent_path();
    collect_tree(urdf, m);
    resolve_roles(m);
    build_chain(m);
    compute_fixed_frames(m);
    compute_reach_bound(m);
    return m;
  }

 private:
  [[noreturn]] void fail(const std::string& why) const {
    throw RobotModelError("robot model '" + path_ + "': " + why);
  }

  Geometry convert_geometry(const urdf::Geometry& g, const std::string& where) const {
    Geometry out;
    switch (g.type) {
      case urdf::Geometry::BOX: {
        const auto& b = static_cast<const urdf::Box&>(g);
        out.type = Geometry::Type::box;
        out.box_size = Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z);
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& c = static_cast<const urdf::Cylinder&>(g);
        out.type = Geometry::Type::cylinder;
        out.radius = c.radius;
        out.length = c.length;
        break;
      }
      case urdf::Geometry::SPHERE:
        out.type = Geometry::Type::sphere;
        out.radius = static_cast<const urdf::Sphere&>(g).radius;
        break;
      case urdf::Geometry::MESH: {
        const auto& mesh = static_cast<const urdf::Mesh&>(g);
        out.type = Geometry::Type::mesh;
        std::string f = mesh.filename;
        if (f.rfind("file://", 0) == 0) f = f.substr(7);
        if (f.find("://") != std::string::npos)
          fail(where + ": mesh '" + mesh.filename + "': only paths relative to the URDF or file:// are supported");
        std::filesystem::path p(f);
        if (p.is_relative()) p = base_dir_ / p;
        out.mesh_path = p.lexically_normal().string();
        out.mesh_scale = Eigen::Vector3d(mesh.scale.x, mesh.scale.y, mesh.scale.z);
        break;
      }
    }
    return out;
  }

  // Links breadth-first from the root, so parents precede children; joints in the order their
  // child links appear.
  void collect_tree(const urdf::ModelInterface& urdf, RobotModel& m) {
    auto root = urdf.getRoot();
    if (!root) fail("no root link");
    std::deque<urdf::LinkConstSharedPtr> queue{root};
    std::map<std::string, int> link_idx;
    std::vector<urdf::JointConstSharedPtr> ujoints;
    while (!queue.empty()) {
      auto ul = queue.front();
      queue.pop_front();
      Link link;
      link.name = ul->name;
      if (ul->inertial) {
        Inertial in;
        in.mass = ul->inertial->mass;
        const Eigen::Isometry3d X = to_eigen(ul->inertial->origin);
        Eigen::Matrix3d I;
        const auto& ui = *ul->inertial;
        I << ui.ixx, ui.ixy, ui.ixz, ui.ixy, ui.iyy, ui.iyz, ui.ixz, ui.iyz, ui.izz;
        in.p_link_com = X.translation();
        in.I_com_link = X.linear() * I * X.linear().transpose();
        link.inertial = in;
      }
      auto visuals = ul->visual_array;
      if (visuals.empty() && ul->visual) visuals.push_back(ul->visual);
      for (const auto& uv : visuals) {
        if (!uv || !uv->geometry) continue;
        VisualShape v;
        v.name = uv->name;
        v.geometry = convert_geometry(*uv->geometry, "link '" + ul->name + "' visual");
        v.X_link_geometry = to_eigen(uv->origin);
        v.material = uv->material_name;
        // urdfdom resolves a by-name reference only for some visuals: look it up ourselves.
        const auto global = urdf.materials_.find(uv->material_name);
        if (global != urdf.materials_.end() && global->second) {
          const auto& c = global->second->color;
          v.rgba = Eigen::Vector4d(c.r, c.g, c.b, c.a);
        } else if (uv->material) {
          const auto& c = uv->material->color;
          v.rgba = Eigen::Vector4d(c.r, c.g, c.b, c.a);
        }
        link.visuals.push_back(std::move(v));
      }
      auto collisions = ul->collision_array;
      if (collisions.empty() && ul->collision) collisions.push_back(ul->collision);
      for (const auto& uc : collisions) {
        if (!uc || !uc->geometry) continue;
        CollisionShape c;
        c.name = uc->name;
        c.geometry = convert_geometry(*uc->geometry, "link '" + ul->name + "' collision");
        c.X_link_geometry = to_eigen(uc->origin);
        link.collisions.push_back(std::move(c));
      }
      link_idx[link.name] = static_cast<int>(m.links_.size());
      m.links_.push_back(std::move(link));
      if (ul->parent_joint) ujoints.push_back(ul->parent_joint);
      for (const auto& child : ul->child_links) queue.push_back(child);
    }
    for (const auto& uj : ujoints) {
      Joint j;
      j.name = uj->name;
      switch (uj->type) {
        case urdf::Joint::REVOLUTE: j.type = JointType::revolute; break;
        case urdf::Joint::CONTINUOUS: j.type = JointType::continuous; break;
        case urdf::Joint::PRISMATIC: j.type = JointType::prismatic; break;
        case urdf::Joint::FLOATING: j.type = JointType::floating; break;
        case urdf::Joint::PLANAR: j.type = JointType::planar; break;
        case urdf::Joint::FIXED: j.type = JointType::fixed; break;
        default: fail("joint '" + uj->name + "' has an unknown type");
      }
      j.parent_link = link_idx.at(uj->parent_link_name);
      j.child_link = link_idx.at(uj->child_link_name);
      j.X_parent_joint = to_eigen(uj->parent_to_joint_origin_transform);
      Eigen::Vector3d axis(uj->axis.x, uj->axis.y, uj->axis.z);
      if (j.movable() && axis.norm() < 1e-12) fail("joint '" + uj->name + "' has a zero axis");
      j.axis = axis.norm() > 0 ? Eigen::Vector3d(axis.normalized()) : Eigen::Vector3d::UnitZ();
      if (uj->limits) {
        j.lower = uj->limits->lower;
        j.upper = uj->limits->upper;
        j.velocity = uj->limits->velocity;
        j.effort = uj->limits->effort;
      }
      if (uj->dynamics) {
        j.damping = uj->dynamics->damping;
        j.friction = uj->dynamics->friction;
      }
      const int ji = static_cast<int>(m.joints_.size());
      m.links_[j.child_link].parent_joint = ji;
      m.links_[j.parent_link].child_joints.push_back(ji);
      m.joints_.push_back(std::move(j));
    }
    for (const auto& uj : ujoints) {
      if (!uj->mimic) continue;
      Mimic mim;
      mim.joint = m.joint_index(uj->mimic->joint_name);
      if (mim.joint < 0) fail("joint '" + uj->name + "' mimics unknown joint '" + uj->mimic->joint_name + "'");
      mim.multiplier = uj->mimic->multiplier;
      mim.offset = uj->mimic->offset;
      m.joints_[m.joint_index(uj->name)].mimic = mim;
    }
  }

  int need_link(const RobotModel& m, const std::string& name, const char* role) const {
    const int i = m.link_index(name);
    if (i < 0) fail(std::string("no link '") + name + "' (" + role + ")");
    return i;
  }

  // Joints from `from` (ancestor) down to `to`; fails if `from` is not an ancestor.
  std::vector<int> path(const RobotModel& m, int from, int to) const {
    std::vector<int> joints;
    int l = to;
    while (l != from) {
      const int j = m.links_[l].parent_joint;
      if (j < 0) fail("link '" + m.links_[from].name + "' is not an ancestor of '" + m.links_[to].name + "'");
      joints.push_back(j);
      l = m.joints_[j].parent_link;
    }
    return {joints.rbegin(), joints.rend()};
  }

  void resolve_roles(RobotModel& m) {
    m.base_link_ = need_link(m, config_.base_link, "base");
    m.flange_link_ = need_link(m, config_.flange_link, "flange");
    m.tcp_link_ = need_link(m, config_.tcp_link, "tcp");
    m.camera_link_ = need_link(m, config_.camera_link, "camera");
    if (config_.arm_joints.size() != 7) fail("the arm needs exactly 7 joints in the configuration");
    for (int k = 0; k < 7; ++k) {
      const int j = m.joint_index(config_.arm_joints[k]);
      if (j < 0) fail("no joint '" + config_.arm_joints[k] + "' (arm joint " + std::to_string(k + 1) + ")");
      const Joint& jt = m.joints_[j];
      if (jt.type != JointType::revolute) fail("arm joint '" + jt.name + "' is not revolute");
      if (!(jt.lower < jt.upper)) fail("arm joint '" + jt.name + "' has no valid position limits");
      m.arm_joints_[k] = j;
      m.q_lower_[k] = jt.lower;
      m.q_upper_[k] = jt.upper;
      m.v_max_[k] = jt.velocity;
      m.tau_max_[k] = jt.effort;
    }
    // The movable joints from base to tcp must be exactly the arm joints, in order.
    std::vector<int> movable;
    for (int j : path(m, m.base_link_, m.tcp_link_))
      if (m.joints_[j].movable()) movable.push_back(j);
    if (movable.size() != 7 || !std::equal(movable.begin(), movable.end(), m.arm_joints_.begin()))
      fail("the movable joints from '" + config_.base_link + "' to '" + config_.tcp_link +
           "' are not the 7 arm joints in order");
    for (const auto& name : config_.finger_joints) {
      const int j = m.joint_index(name);
      if (j < 0) fail("no joint '" + name + "' (finger)");
      if (m.joints_[j].type != JointType::prismatic) fail("finger joint '" + name + "' is not prismatic");
      m.finger_joints_.push_back(j);
    }
  }

  // Spatial inertia of link l plus everything hanging off it that is not in `on_chain`, with
  // movable joints at q = 0, expressed in link l's frame.
  KDL::RigidBodyInertia lumped_inertia(const RobotModel& m, int l, const std::vector<bool>& on_chain) const {
    KDL::RigidBodyInertia I = KDL::RigidBodyInertia::Zero();
    if (const auto& in = m.links_[l].inertial) {
      const Eigen::Matrix3d& c = in->I_com_link;
      I = KDL::RigidBodyInertia(in->mass, to_kdl(in->p_link_com),
                                KDL::RotationalInertia(c(0, 0), c(1, 1), c(2, 2), c(0, 1), c(0, 2), c(1, 2)));
    }
    for (int j : m.links_[l].child_joints) {
      const int child = m.joints_[j].child_link;
      if (on_chain[child]) continue;
      I = I + to_kdl(joint_transform(m.joints_[j], 0.0)) * lumped_inertia(m, child, on_chain);
    }
    return I;
  }

  void build_chain(RobotModel& m) {
    const std::vector<int> joints = path(m, m.base_link_, m.tcp_link_);
    std::vector<bool> on_chain(m.links_.size(), false);
    on_chain[m.base_link_] = true;
    for (int j : joints) on_chain[m.joints_[j].child_link] = true;
    auto chain = std::make_shared<KDL::Chain>();
    for (int j : joints) {
      const Joint& jt = m.joints_[j];
      const KDL::Frame F_parent_joint = to_kdl(jt.X_parent_joint);
      // KDL wants the axis and its point in the segment's base (= parent link) frame.
      KDL::Joint kj = jt.movable()
                          ? KDL::Joint(jt.name, F_parent_joint.p, F_parent_joint.M * to_kdl(jt.axis), KDL::Joint::RotAxis)
                          : KDL::Joint(jt.name, KDL::Joint::None);
      chain->addSegment(KDL::Segment(m.links_[jt.child_link].name, kj, F_parent_joint,
                                     lumped_inertia(m, jt.child_link, on_chain)));
    }
    m.chain_ = chain;
  }

  Eigen::Isometry3d fixed_transform(const RobotModel& m, int from, int to, const char* what) const {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    for (int j : path(m, from, to)) {
      if (m.joints_[j].movable()) fail(std::string("a movable joint lies between the flange and the ") + what);
      X = X * m.joints_[j].X_parent_joint;
    }
    return X;
  }

  void compute_fixed_frames(RobotModel& m) {
    m.X_flange_tcp_ = fixed_transform(m, m.flange_link_, m.tcp_link_, "tcp");
    m.X_flange_camera_ = fixed_transform(m, m.flange_link_, m.camera_link_, "camera");
    // Tool mass: every link below the flange.
    std::vector<int> stack{m.flange_link_};
    m.tool_mass_ = 0.0;
    while (!stack.empty()) {
      const int l = stack.back();
      stack.pop_back();
      if (l != m.flange_link_ && m.links_[l].inertial) m.tool_mass_ += m.links_[l].inertial->mass;
      for (int j : m.links_[l].child_joints) stack.push_back(m.joints_[j].child_link);
    }
  }

  static double distance_to_line(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& d) {
    return (p - a).cross(d).norm();
  }

  // The shoulder (A2's origin) is fixed in the base frame if it lies on A1's axis; the wrist
  // centre (A6's origin) is fixed in the flange frame if it lies on A7's axis. Then the target's
  // wrist centre must lie within the sum of link lengths from the shoulder.
  void compute_reach_bound(RobotModel& m) {
    const auto& a = m.arm_joints_;
    // Transform between two links (from is an ancestor of to) with all joints at 0.
    auto X_between = [&](int from_link, int to_link) {
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      for (int j : path(m, from_link, to_link)) X = X * joint_transform(m.joints_[j], 0.0);
      return X;
    };
    // Joint frame of joint j (before its motion) relative to from_link.
    auto X_joint_frame = [&](int from_link, int j) {
      return X_between(from_link, m.joints_[j].parent_link) * m.joints_[j].X_parent_joint;
    };
    const Eigen::Isometry3d X_base_j1 = X_joint_frame(m.base_link_, a[0]);
    m.p_base_shoulder_ = X_joint_frame(m.base_link_, a[1]).translation();
    const bool shoulder_ok = distance_to_line(m.p_base_shoulder_, X_base_j1.translation(),
                                              X_base_j1.linear() * m.joints_[a[0]].axis) < 1e-9;
    const int link6 = m.joints_[a[5]].child_link;
    const Eigen::Isometry3d X_l6_j7 = X_joint_frame(link6, a[6]);
    const bool wrist_ok = distance_to_line(Eigen::Vector3d::Zero(), X_l6_j7.translation(),
                                           X_l6_j7.linear() * m.joints_[a[6]].axis) < 1e-9;
    m.p_flange_wrist_ = X_between(link6, m.flange_link_).inverse() * Eigen::Vector3d::Zero();
    double reach = 0.0;
    for (int k = 1; k < 5; ++k) reach += X_joint_frame(m.joints_[a[k]].child_link, a[k + 1]).translation().norm();
    m.max_reach_ = reach;
    m.has_reach_bound_ = shoulder_ok && wrist_ok;
  }

  std::string path_;
  RobotModelConfig config_;
  std::filesystem::path base_dir_;
};

RobotModel RobotModel::load(const std::string& urdf_path, const RobotModelConfig& config) {
  std::ifstream in(urdf_path, std::ios::binary);
  if (!in) throw RobotModelError("robot model '" + urdf_path + "': cannot open the URDF file");
  std::stringstream ss;
  ss << in.rdbuf();
  urdf::ModelInterfaceSharedPtr urdf;
  std::string messages;
  {
    std::lock_guard<std::mutex> lock(console_mutex());
    CollectingHandler handler;
    console_bridge::useOutputHandler(&handler);
    try {
      urdf = urdf::parseURDF(ss.str());
    } catch (const std::exception& e) {
      urdf.reset();
      messages = e.what();
    }
    console_bridge::restorePreviousOutputHandler();
    if (messages.empty()) messages = handler.text();
  }
  if (!urdf)
    throw RobotModelError("robot model '" + urdf_path + "': not a valid URDF" +
                          (messages.empty() ? std::string() : ": " + messages));
  return RobotModelBuilder(urdf_path, config).build(*urdf);
}

}  // namespace ersa::robot
