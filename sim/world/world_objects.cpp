// The objects: spawning (a rigid body from its class's description), removing, their state, and
// what lies under them (a ray down).
#include "world/world.hpp"

#include <limits>
#include <stdexcept>

#include "world/world_bullet.hpp"

namespace world {

using namespace detail;

int World::spawn_object(const std::string& class_name, const Eigen::Isometry3d& X) {
  const ObjectClassConfig* cls = scenario_.find_class(class_name);
  if (!cls) throw std::runtime_error("spawn_object: unknown object class '" + class_name + "'");
  const auto& ph = scenario_.physics;
  auto o = std::make_unique<Object>();
  o->id = next_object_id_++;
  o->cls = cls;
  const auto e = cls->extents();  // half extents: a cylinder's radius twice, then its half height
  if (cls->shape == Shape::Box) o->shape = std::make_unique<btBoxShape>(btVector3(0.5 * e[0], 0.5 * e[1], 0.5 * e[2]));
  else o->shape = std::make_unique<btCylinderShapeZ>(btVector3(0.5 * e[0], 0.5 * e[1], 0.5 * e[2]));
  o->shape->setMargin(ph.collision_margin);
  btVector3 inertia;
  o->shape->calculateLocalInertia(cls->mass, inertia);
  btRigidBody::btRigidBodyConstructionInfo info(cls->mass, nullptr, o->shape.get(), inertia);
  info.m_friction = cls->friction;
  info.m_restitution = ph.restitution;
  info.m_startWorldTransform = bt(X);
  info.m_linearDamping = 0;
  info.m_angularDamping = 0;
  info.m_rollingFriction = ph.rolling_friction;
  info.m_spinningFriction = ph.spinning_friction;
  o->body = std::make_unique<btRigidBody>(info);
  o->body->setActivationState(DISABLE_DEACTIVATION);  // sleeping off: a sleeping object ignores a slow gripper
  o->body->setUserIndex(int(BodyKind::Object));
  o->body->setUserIndex2(o->id);
  if (ph.friction_anchors) o->body->setCollisionFlags(o->body->getCollisionFlags() | btCollisionObject::CF_HAS_FRICTION_ANCHOR);
  if (ph.object_sleeping) {
    o->body->forceActivationState(ACTIVE_TAG);
    o->body->setSleepingThresholds(ph.sleep_linear_speed, ph.sleep_angular_speed);
  }
  bt_->world.addRigidBody(o->body.get(), kGroupObject, kGroupStatic | kGroupObject | kGroupRobot);
  quiet_steps_ = 0;
  const int id = o->id;
  objects_.push_back(std::move(o));
  return id;
}

bool World::remove_object(int id) {
  for (auto it = objects_.begin(); it != objects_.end(); ++it) {
    if ((*it)->id != id) continue;
    if (id == bt_->lock_id) release_grasp_lock();
    bt_->world.removeRigidBody((*it)->body.get());
    objects_.erase(it);
    quiet_steps_ = 0;
    // Whatever rested on it may fall now.
    for (auto& o : objects_) o->body->activate();
    return true;
  }
  return false;
}

// Inside a free-step group the arm's reported state is predicted and Bullet's bodies stay where
// the group began; a locked object is reported where the predicted hand carries it, so that what
// the cameras and the program see of a grasp does not lag the hand by a step.
Eigen::Isometry3d World::X_world_object_of(const Object& o) const {
  if (group_n_ > 0 && bt_->lock && o.body.get() == bt_->lock_body) return X_world_tcp() * group_X_tcp_locked_;
  return eig(o.body->getWorldTransform());
}

ObjectState World::state_of(const Object& o) const {
  ObjectState s;
  s.id = o.id;
  s.class_name = o.cls->name;
  s.class_index = int(o.cls - scenario_.object_classes.data());
  s.X_world_object = X_world_object_of(o);
  s.v_world = eig(o.body->getLinearVelocity());
  s.w_world = eig(o.body->getAngularVelocity());
  return s;
}

std::vector<ObjectState> World::objects() const {
  std::vector<ObjectState> out;
  for (const auto& o : objects_) out.push_back(state_of(*o));
  return out;
}

std::optional<ObjectState> World::object(int id) const {
  for (const auto& o : objects_)
    if (o->id == id) return state_of(*o);
  return std::nullopt;
}

void World::object_position_speed(const Object& o, int* id, int* class_index, Eigen::Vector3d* p, double* speed) const {
  *id = o.id;
  *class_index = int(o.cls - scenario_.object_classes.data());
  *p = X_world_object_of(o).translation();
  *speed = o.body->getLinearVelocity().length();
}

void World::object_pose(const Object& o, int* id, int* class_index, Eigen::Isometry3d* X) const {
  *id = o.id;
  *class_index = int(o.cls - scenario_.object_classes.data());
  *X = X_world_object_of(o);
}

SurfaceBelow World::surface_below(const Eigen::Vector3d& p, int except_id) const {
  // All hits, nearest first that is neither the robot nor the excepted object.
  const btVector3 from = bt(p), to = bt(Eigen::Vector3d(p.x(), p.y(), -scenario_.table.height - 1.0));
  btCollisionWorld::AllHitsRayResultCallback cb(from, to);
  cb.m_collisionFilterGroup = kGroupObject;
  cb.m_collisionFilterMask = kGroupStatic | kGroupObject;
  bt_->world.rayTest(from, to, cb);
  SurfaceBelow best;
  double best_f = 2.0;
  for (int i = 0; i < cb.m_collisionObjects.size(); ++i) {
    const btCollisionObject* o = cb.m_collisionObjects[i];
    const auto kind = BodyKind(o->getUserIndex());
    if (kind == BodyKind::Robot || (kind == BodyKind::Object && o->getUserIndex2() == except_id)) continue;
    if (cb.m_hitFractions[i] < best_f) {
      best_f = cb.m_hitFractions[i];
      best.kind = kind;
      best.object_id = kind == BodyKind::Object ? o->getUserIndex2() : -1;
      best.z = cb.m_hitPointWorld[i].z();
    }
  }
  return best;
}

double World::object_bottom(int id) const {
  for (const auto& o : objects_) {
    if (o->id != id) continue;
    btVector3 lo, hi;
    o->body->getCollisionShape()->getAabb(o->body->getWorldTransform(), lo, hi);
    return lo.z();  // box and cylinder shapes keep their margin inside the given extents
  }
  return std::numeric_limits<double>::infinity();
}

double World::gap_below(int id, SurfaceBelow* below) const {
  for (const auto& o : objects_) {
    if (o->id != id) continue;
    const SurfaceBelow s = surface_below(eig(o->body->getWorldTransform().getOrigin()), id);
    if (below) *below = s;
    if (s.kind == BodyKind::None) return std::numeric_limits<double>::infinity();
    return object_bottom(id) - s.z;
  }
  if (below) *below = SurfaceBelow{};
  return std::numeric_limits<double>::infinity();
}

}  // namespace world
