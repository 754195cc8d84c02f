#include "task/arrivals.hpp"

#include <cmath>
#include <random>

#include "world/world.hpp"

namespace task {

using world::World;

namespace {
// Bit-exact uniform [0, 1) from the top 53 bits (std::uniform_real_distribution is not
// specified bit-exactly across standard libraries).
double unit(std::mt19937_64& r) { return double(r() >> 11) * 0x1.0p-53; }
double uniform(std::mt19937_64& r, double lo, double hi) { return lo + (hi - lo) * unit(r); }
}  // namespace

bool Arrivals::returns_to_pickup(const std::string& class_name) const {
  const RoleConfig* role = s_->role_of_class(class_name);
  return role && role_kind(role->kind).returns_to_pickup;
}

const world::FixtureConfig* Arrivals::emptied_fixture(const std::string& class_name) const {
  const RoleConfig* role = s_->role_of_class(class_name);
  return role && role->kind == RoleKind::DeliverInto && role->take_away ? s_->find_fixture(role->fixture) : nullptr;
}

Arrivals::Arrivals(const Scenario& s) : s_(&s) {
  const auto& a = s.arrivals;
  std::mt19937_64 rng(a.seed ^ (s.random_seed * 0x9E3779B97F4A7C15ull));
  std::vector<std::string> classes;
  if (a.mode == ArrivalsConfig::Mode::List) {
    classes = a.sequence;
  } else {
    for (int i = 0; i < a.count; ++i) {
      const auto k = std::size_t(unit(rng) * double(s.object_classes.size()));
      classes.push_back(s.object_classes[std::min(k, s.object_classes.size() - 1)].name);
    }
  }
  const auto& r = s.arrival_area();
  for (const auto& c : classes) {
    PlannedArrival p;
    p.class_name = c;
    // Offsets and yaw in the rectangle's own frame (it may be turned by r.yaw).
    const double dx = uniform(rng, -a.position_range[0], a.position_range[0]);
    const double dy = uniform(rng, -a.position_range[1], a.position_range[1]);
    p.x = r.center[0] + std::cos(r.yaw) * dx - std::sin(r.yaw) * dy;
    p.y = r.center[1] + std::sin(r.yaw) * dx + std::cos(r.yaw) * dy;
    p.yaw = r.yaw + uniform(rng, a.yaw_range[0], a.yaw_range[1]);
    schedule_.push_back(p);
  }
  clear_since_ = a.first_delay - a.delay;  // so the first arrival comes at first_delay
  tracked_.reserve(schedule_.size());
  events_.reserve(2 * schedule_.size());
}

bool Arrivals::attend(const World& w, int id) {
  const auto o = w.object(id);
  if (!o) return false;
  for (const auto& tr : tracked_)
    if (tr.id == id) return true;
  tracked_.push_back({id, returns_to_pickup(o->class_name), emptied_fixture(o->class_name), o->X_world_object.translation().z()});
  clear_ = false;
  return true;
}

void Arrivals::update(World& w) {
  const auto& r = s_->arrival_area();
  const auto& at = s_->attendant;
  const double t = w.time();
  const int held = w.held_object();

  // Is anything resting in (or on the edge of) the rectangle?
  bool occupied = false;
  // A point in the rectangle's own frame.
  const double c = std::cos(r.yaw), sn = std::sin(r.yaw);
  auto local = [&](const Eigen::Vector3d& p) {
    const double dx = p.x() - r.center[0], dy = p.y() - r.center[1];
    return Eigen::Vector2d(c * dx + sn * dy, -sn * dx + c * dy);
  };
  w.for_each_object([&](int, int, const Eigen::Vector3d& p, double) {
    const Eigen::Vector2d l = local(p);
    if (std::abs(l.x()) < 0.5 * r.size[0] + 0.02 && std::abs(l.y()) < 0.5 * r.size[1] + 0.02 && p.z() < 0.1 && p.z() > -0.02)
      occupied = true;
  });

  // Attendant: returned dip objects are taken away.
  for (std::size_t k = 0; k < tracked_.size();) {
    Tracked& tr = tracked_[k];
    auto o = w.object(tr.id);
    if (!o) { tracked_.erase(tracked_.begin() + long(k)); continue; }
    const Eigen::Vector3d p = o->X_world_object.translation();
    if (p.z() > tr.rest_z + at.lift_height) tr.lifted = true;
    bool remove = false;
    if (at.remove_returned_dip && tr.returns && tr.lifted) {
      const Eigen::Vector2d l = local(p);
      const bool in_rect = std::abs(l.x()) <= 0.5 * r.size[0] && std::abs(l.y()) <= 0.5 * r.size[1];
      const bool resting = p.z() < tr.rest_z + 0.005 && o->v_world.norm() < at.rest_speed;
      // The TCP only here: forward kinematics every step costs 3 % of a session.
      const bool clear = held != tr.id && (w.X_world_tcp().translation() - p).norm() > at.gripper_clear_distance;
      if (in_rect && resting && clear) {
        if (tr.settled_since < 0) tr.settled_since = t;
        remove = t - tr.settled_since >= at.settle_time;
      } else {
        tr.settled_since = -1;
      }
    }
    // Delivered into a fixture the attendant empties: at rest in it, the gripper clear.
    if (tr.empties && tr.lifted) {
      const bool inside = world::over_footprint(*tr.empties, p) && p.z() < tr.empties->rim_height;
      const bool resting = o->v_world.norm() < at.rest_speed;
      const bool clear = held != tr.id && (w.X_world_tcp().translation() - p).norm() > at.gripper_clear_distance;
      if (inside && resting && clear) {
        if (tr.settled_since < 0) tr.settled_since = t;
        remove = t - tr.settled_since >= at.settle_time;
      } else {
        tr.settled_since = -1;
      }
    }
    if (remove) {
      events_.push_back({t, ArrivalEvent::Kind::Removed, tr.id, o->class_name});
      w.remove_object(tr.id);
      tracked_.erase(tracked_.begin() + long(k));
      occupied = false;  // re-evaluated next step
      continue;
    }
    ++k;
  }

  // A dip object that was picked will come back to the rectangle: it keeps the place reserved.
  for (const auto& tr : tracked_)
    if (tr.lifted && tr.returns && at.remove_returned_dip) occupied = true;
  if (occupied) {
    clear_ = false;
  } else if (!clear_) {
    clear_ = true;
    clear_since_ = t;
  }
  const PlannedArrival* np = next_ < schedule_.size() ? &schedule_[next_] : nullptr;
  if (!clear_ || !np || t - clear_since_ < s_->arrivals.delay - 1e-12) return;
  // The attendant does not put an object under the gripper.
  const Eigen::Vector3d p_tcp = w.X_world_tcp().translation();
  if (std::hypot(p_tcp.x() - np->x, p_tcp.y() - np->y) > at.gripper_clear_distance || p_tcp.z() > 0.3) {
    const PlannedArrival& p = *np;
    const auto* cls = s_->find_class(p.class_name);
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = Eigen::Vector3d(p.x, p.y, 0.5 * cls->height() + 0.0005);
    X.linear() = Eigen::AngleAxisd(p.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const int id = w.spawn_object(p.class_name, X);
    tracked_.push_back({id, returns_to_pickup(p.class_name), emptied_fixture(p.class_name), X.translation().z()});
    events_.push_back({t, ArrivalEvent::Kind::Arrived, id, p.class_name});
    ++next_;
    clear_ = false;
  }
}

}  // namespace task
