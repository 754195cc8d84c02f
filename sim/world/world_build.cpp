// Building the cell's Bullet bodies from the scenario: the table, the room and the fixtures' solid
// boxes (static), and the robot (URDF body tree -> btMultiBody, colliders, limits, motors).
#include "world/world.hpp"

#include <algorithm>
#include <stdexcept>

#include "world/world_bullet.hpp"

namespace world {

using namespace detail;

btCollisionObject* World::add_static_box(const Eigen::Vector3d& half, const Eigen::Vector3d& centre, double friction, BodyKind kind) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = centre;
  return add_static_box(half, X, friction, kind);
}

btCollisionObject* World::add_static_box(const Eigen::Vector3d& half, const Eigen::Isometry3d& X_world_box, double friction, BodyKind kind) {
  const auto& ph = scenario_.physics;
  auto shape = std::make_unique<btBoxShape>(bt(half));
  shape->setMargin(ph.collision_margin);
  auto obj = std::make_unique<btCollisionObject>();
  obj->setCollisionShape(shape.get());
  btTransform T;
  T.setIdentity();
  // A turned box's basis; the unturned keep Bullet's identity exactly.
  if (!X_world_box.linear().isIdentity(0.0)) T = bt(X_world_box);
  T.setOrigin(bt(Eigen::Vector3d(X_world_box.translation())));
  obj->setWorldTransform(T);
  obj->setFriction(friction);
  obj->setRestitution(ph.restitution);
  obj->setCollisionFlags(obj->getCollisionFlags() | btCollisionObject::CF_STATIC_OBJECT);
  obj->setUserIndex(int(kind));
  bt_->world.addCollisionObject(obj.get(), kGroupStatic, kGroupObject | kGroupRobot);
  btCollisionObject* raw = obj.get();
  bt_->shapes.push_back(std::move(shape));
  bt_->statics.push_back(std::move(obj));
  return raw;
}

void World::build_static() {
  const auto& t = scenario_.table;
  bt_->table = add_static_box({0.5 * t.size[0], 0.5 * t.size[1], 0.5 * t.thickness}, {t.center[0], t.center[1], -0.5 * t.thickness},
                       t.friction, BodyKind::Table);
  // The fixtures' solid boxes (a container's bottom plate and walls, fixture_solids), as the
  // cell's drawing shows them.
  for (const auto& fx : scenario_.fixtures)
    for (const FixtureBox& b : fixture_solids(fx))
      add_static_box(0.5 * b.size, b.X_world_box, t.friction, BodyKind::Container);
  build_room();
}

// The room around the cell: four legs under the slab's corners and a floor at their foot, so an
// object put down past the table edge lands somewhere.
void World::build_room() {
  const auto& t = scenario_.table;
  const double leg_h = t.height - t.thickness, lw = t.leg_width;
  const double hx = 0.5 * t.size[0] - 0.5 * lw, hy = 0.5 * t.size[1] - 0.5 * lw;
  for (int sx : {-1, 1})
    for (int sy : {-1, 1})
      add_static_box({0.5 * lw, 0.5 * lw, 0.5 * leg_h}, {t.center[0] + sx * hx, t.center[1] + sy * hy, -t.thickness - 0.5 * leg_h},
                     t.friction, BodyKind::Table);
  // A 0.1 m thick floor slab, 8 m square around the table: nothing the arm can throw leaves it.
  add_static_box({4.0, 4.0, 0.05}, {t.center[0], t.center[1], -t.height - 0.05}, t.floor_friction, BodyKind::Floor);
}

// The URDF -> btMultiBody builder. Bullet puts each link frame at its centre of mass with a
// diagonal inertia; our bodies keep the URDF link axes, so the principal-axes rotation is not
// modelled (the inertias here are axis-aligned by construction; small products are dropped).
void World::build_robot() {
  const auto& ph = scenario_.physics;
  const int n = int(tree_.bodies.size());
  const TreeBody& base = tree_.base;
  auto inertia_diag = [](const TreeBody& b) {
    return btVector3(std::max(b.inertia(0, 0), 1e-7), std::max(b.inertia(1, 1), 1e-7), std::max(b.inertia(2, 2), 1e-7));
  };
  bt_->mb = std::make_unique<btMultiBody>(n, base.mass, inertia_diag(base), /*fixedBase=*/true, /*canSleep=*/false);
  btMultiBody* mb = bt_->mb.get();
  for (int i = 0; i < n; ++i) {
    const TreeBody& b = tree_.bodies[i];
    const TreeBody& p = b.parent < 0 ? base : tree_.bodies[b.parent];
    const Eigen::Vector3d parent_com_to_pivot = b.X_parent_joint.translation() - p.com;  // parent axes
    const btQuaternion rot_parent_to_this = bt_quat(b.X_parent_joint.linear().transpose());
    const btVector3 axis = bt(b.axis);
    if (b.joint == TreeBody::Joint::Revolute)
      mb->setupRevolute(i, b.mass, inertia_diag(b), b.parent, rot_parent_to_this, axis, bt(parent_com_to_pivot), bt(b.com), true);
    else
      mb->setupPrismatic(i, b.mass, inertia_diag(b), b.parent, rot_parent_to_this, axis, bt(parent_com_to_pivot), bt(b.com), true);
    mb->getLink(i).m_jointName = nullptr;
  }
  mb->setBaseWorldTransform(bt(X_world_base_ * Eigen::Translation3d(base.com)));
  mb->setLinearDamping(0.0);   // Bullet's default 0.04 would act like unmodelled friction
  mb->setAngularDamping(0.0);
  mb->setHasSelfCollision(false);
  mb->setCanSleep(false);
  mb->setUseGyroTerm(true);
  mb->finalizeMultiDof();
  bt_->world.addMultiBody(mb, kGroupRobot, kGroupStatic | kGroupObject);

  // Colliders: one compound per body, children placed relative to the body's COM frame.
  auto make_collider = [&](const TreeBody& b, int link) {
    if (b.shapes.empty()) return;
    auto compound = std::make_unique<btCompoundShape>();
    bool pad = false;
    for (const auto& s : b.shapes) {
      std::unique_ptr<btCollisionShape> leaf;
      if (s.type == Primitive::Type::Box) leaf = std::make_unique<btBoxShape>(bt(Eigen::Vector3d(0.5 * s.size)));
      else if (s.type == Primitive::Type::Cylinder)
        leaf = std::make_unique<btCylinderShapeZ>(btVector3(s.size[0], s.size[0], 0.5 * s.size[1]));
      else leaf = std::make_unique<btSphereShape>(s.size[0]);
      leaf->setMargin(ph.collision_margin);
      if (s.name == "pad") {
        pad = true;
        bt_->pad_shapes.push_back(leaf.get());
      }
      Eigen::Isometry3d X_com_shape = Eigen::Translation3d(-b.com) * s.X_body_shape;
      compound->addChildShape(bt(X_com_shape), leaf.get());
      bt_->shapes.push_back(std::move(leaf));
    }
    compound->setMargin(ph.collision_margin);
    auto col = std::make_unique<btMultiBodyLinkCollider>(mb, link);
    col->setCollisionShape(compound.get());
    col->setFriction(pad ? scenario_.robot.pad_friction : scenario_.robot.link_friction);
    col->setRestitution(ph.restitution);
    col->setUserIndex(int(BodyKind::Robot));
    col->setUserIndex2(link);
    col->setActivationState(DISABLE_DEACTIVATION);
    if (pad && ph.friction_anchors) col->setCollisionFlags(col->getCollisionFlags() | btCollisionObject::CF_HAS_FRICTION_ANCHOR);
    if (link < 0) {
      col->setCollisionFlags(col->getCollisionFlags() | btCollisionObject::CF_STATIC_OBJECT);
      bt_->world.addCollisionObject(col.get(), kGroupRobot, kGroupObject);  // the base stands on the table
      mb->setBaseCollider(col.get());
    } else {
      bt_->world.addCollisionObject(col.get(), kGroupRobot, kGroupStatic | kGroupObject);
      mb->getLink(link).m_collider = col.get();
    }
    bt_->shapes.push_back(std::move(compound));
    bt_->colliders.push_back(std::move(col));
  };
  make_collider(base, -1);
  for (int i = 0; i < n; ++i) make_collider(tree_.bodies[i], i);

  // Arm joints by name, fingers, limits, friction motors.
  for (int j : model_.arm_joints()) {
    const int b = tree_.find_body(model_.links()[model_.joints()[j].child_link].name);
    if (b < 0) throw std::runtime_error(model_.source_path() + ": arm joint '" + model_.joints()[j].name + "' not movable");
    arm_body_.push_back(b);
  }
  for (int j : model_.finger_joints()) {
    const int b = tree_.find_body(model_.links()[model_.joints()[j].child_link].name);
    if (b >= 0) finger_body_.push_back(b);
  }
  Eigen::Isometry3d X;
  if (!tree_.find_frame(model_.links()[model_.flange_link()].name, &flange_body_, &X))
    throw std::runtime_error("flange link not found in the body tree");
  X_flangebody_flange_ = X;
  for (int i = 0; i < n; ++i) {
    const TreeBody& b = tree_.bodies[i];
    if (b.upper > b.lower) {
      auto lim = std::make_unique<btMultiBodyJointLimitConstraint>(mb, i, b.lower, b.upper);
      bt_->world.addMultiBodyConstraint(lim.get());
      bt_->constraints.push_back(std::move(lim));
    }
  }
  for (int k = 0; k < 7; ++k) {
    auto m = std::make_unique<JointMotor>(mb, arm_body_[k]);
    bt_->friction_motors.push_back(m.get());
    bt_->friction_torque.push_back(tree_.bodies[arm_body_[k]].friction);
    bt_->world.addMultiBodyConstraint(m.get());
    bt_->constraints.push_back(std::move(m));
  }
  for (int b : finger_body_) {
    auto m = std::make_unique<JointMotor>(mb, b);
    bt_->finger_motors.push_back(m.get());
    bt_->world.addMultiBodyConstraint(m.get());
    bt_->constraints.push_back(std::move(m));
  }
  bt_->lock_finger_q.reserve(finger_body_.size());
  bt_->lock_candidate_finger_q.reserve(finger_body_.size());
  if (finger_body_.size() == 2) {
    // Keeps the two fingers symmetric (the URDF's mimic joint): qd_left = qd_right.
    auto g = std::make_unique<btMultiBodyGearConstraint>(mb, finger_body_[0], mb, finger_body_[1], btVector3(0, 0, 0),
                                                          btVector3(0, 0, 0), btMatrix3x3::getIdentity(),
                                                          btMatrix3x3::getIdentity());
    g->setGearRatio(-1.0);
    // Position feedback too: velocity coupling alone lets the pair's common mode creep when both
    // fingers push at their force cap (a held object slid 2 cm along the closing axis in 9 s).
    g->setErp(0.2);
    g->setMaxAppliedImpulse(200.0 * ph.dt);
    bt_->gear = g.get();
    bt_->world.addMultiBodyConstraint(g.get());
    bt_->constraints.push_back(std::move(g));
  }
  bt_->scratch_q.resize(mb->getNumLinks() + 1);
  bt_->scratch_m.resize(mb->getNumLinks() + 1);
}

}  // namespace world
