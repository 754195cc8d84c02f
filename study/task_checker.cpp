#include "study/task_checker.hpp"

#include <algorithm>
#include <cmath>

#include "world/world.hpp"

namespace study {

std::string_view to_string(Outcome o) { return ersa::fields::enum_name(o); }

double symmetric_rotation_distance(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b, double symmetry) {
  if (symmetry <= 0.0) return std::acos(std::clamp(a.col(2).dot(b.col(2)), -1.0, 1.0));
  const int n = std::max(1, int(std::lround(2 * M_PI / symmetry)));
  double best = M_PI;
  for (int k = 0; k < n; ++k) {
    const Eigen::Matrix3d r = a.transpose() * b * Eigen::AngleAxisd(k * symmetry, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    best = std::min(best, Eigen::AngleAxisd(r).angle());
  }
  return best;
}

namespace {
double tilt_of(const Eigen::Matrix3d& R) { return std::acos(std::clamp(R(2, 2), -1.0, 1.0)); }
}  // namespace

RestState rest_state(const world::World& w, int id, const CheckerConfig& cfg) {
  RestState r;
  const auto o = w.object(id);
  if (!o) return r;
  r.slow = o->v_world.norm() < cfg.rest_speed;
  r.touching_robot = w.touches_robot(id) || w.held_object() == id;
  world::SurfaceBelow below;
  r.gap = w.gap_below(id, &below);
  r.below = below.kind;
  r.tilt = std::acos(std::clamp(o->X_world_object.linear()(2, 2), -1.0, 1.0));
  r.at_rest = r.slow && !r.touching_robot && std::abs(r.gap) <= cfg.rest_gap;
  return r;
}

bool resting_upright_on_table(const world::World& w, int id, const CheckerConfig& cfg) {
  const RestState r = rest_state(w, id, cfg);
  return r.at_rest && r.below == world::BodyKind::Table && r.tilt <= cfg.upright_tolerance;
}

namespace {
const char* surface_name(world::BodyKind k) {
  switch (k) {
    case world::BodyKind::Table: return "table";
    case world::BodyKind::Container: return "container";
    case world::BodyKind::Object: return "object";
    case world::BodyKind::Floor: return "floor";
    default: return "none";
  }
}
}  // namespace

bool TaskReport::class_handled(const std::string& class_name) const {
  int n = 0;
  for (const auto& o : objects) {
    if (o.class_name != class_name || !o.counted) continue;
    if (o.outcome != Outcome::Correct) return false;
    ++n;
  }
  return n > 0;
}

TaskChecker::TaskChecker(const task::Scenario& scenario, const task::Arrivals& arrivals, CheckerConfig config)
    : s_(&scenario), arrivals_(&arrivals), cfg_(config) {
  tracks_.reserve(64);
}

TaskChecker::Track* TaskChecker::find(int id) {
  for (auto& t : tracks_)
    if (t.id == id) return &t;
  return nullptr;
}

int TaskChecker::first_free_mark(const world::World& w, const world::FixtureConfig* marks, int except_id) const {
  if (!marks) return -1;
  for (std::size_t i = 0; i < marks->positions.size(); ++i) {
    bool occupied = false;
    const Eigen::Vector2d c = world::mark_xy(*marks, i);
    w.for_each_object([&](int id, int, const Eigen::Vector3d& p, double) {
      if (id != except_id && p.z() < cfg_.cross_object_max_z && std::hypot(p.x() - c.x(), p.y() - c.y()) < cfg_.cross_free_radius)
        occupied = true;
    });
    if (!occupied) return int(i);
  }
  return -1;
}

void TaskChecker::observe(const world::World& w) {
  const auto& events = arrivals_->events();
  for (; events_seen_ < events.size(); ++events_seen_) {
    const auto& e = events[events_seen_];
    if (e.kind == task::ArrivalEvent::Kind::Arrived) {
      Track t;
      t.id = e.object_id;
      t.arrival = int(tracks_.size());
      t.class_name = e.class_name;
      if (const auto* role = s_->role_of_class(e.class_name)) {
        t.kind = role->kind;
        t.fixture = s_->find_fixture(role->fixture);
        t.depth = role->depth;
      }
      if (const auto* cls = s_->find_class(e.class_name)) {
        t.half_height = 0.5 * cls->height();
        t.symmetry = cls->symmetry_angle();
      }
      if (auto o = w.object(e.object_id)) t.X_pickup = t.X_last = o->X_world_object;
      tracks_.push_back(std::move(t));
    } else if (Track* t = find(e.object_id)) {
      t->removed = true;
    }
  }
  const int held = w.held_object();
  for (auto& t : tracks_) {
    if (t.removed) continue;
    auto o = w.object(t.id);
    if (!o) {
      t.removed = true;
      continue;
    }
    const Eigen::Isometry3d& X = o->X_world_object;
    const bool is_held = held == t.id;
    t.speed = o->v_world.norm();
    if (!t.grasped && !is_held && t.speed < cfg_.rest_speed) t.X_pickup = X;
    const Eigen::Vector3d p = X.translation();
    const double bottom = p.z() - t.half_height * std::abs(X.linear()(2, 2));
    if (is_held) {
      t.grasped = true;
      t.held = true;
      t.unheld_steps = 0;
      if (t.kind == task::RoleKind::DipAndReturn && t.fixture && world::over_footprint(*t.fixture, p)) {
        const double depth = t.fixture->rim_height - bottom;
        t.dip_depth = std::max(t.dip_depth, depth);
        if (depth >= t.depth) t.dipped = true;
      }
    } else if (t.held) {
      if (t.unheld_steps == 0) {  // candidate release: remember where it was let go
        // Height above whatever is below (table, container, floor), not above z = 0.
        const double gap = w.gap_below(t.id);
        t.release_bottom = std::isfinite(gap) ? gap : bottom;
        t.release_cross = t.kind == task::RoleKind::PlaceOnFirstFree ? first_free_mark(w, t.fixture, t.id) : -1;
      }
      if (++t.unheld_steps >= cfg_.release_steps) {
        t.held = false;
        t.released_once = true;
        if (t.release_bottom > cfg_.drop_height) {
          t.dropped = true;
          t.drop_detail = "let go with its bottom " + std::to_string(int(std::lround(t.release_bottom * 1000))) + " mm above the surface below";
        }
        if (t.kind == task::RoleKind::PlaceOnFirstFree) t.expected_cross = t.release_cross;
      }
    }
    t.X_last = X;
  }
}

TaskReport TaskChecker::finish(const world::World& w, ersa::RunEnd end, ersa::MoveOutcome move) const {
  TaskReport rep;
  const auto& schedule = arrivals_->schedule();
  const int held = w.held_object();
  std::optional<Outcome> run_failure;
  switch (end) {
    case ersa::RunEnd::ProgramError: run_failure = Outcome::ProgramError; break;
    case ersa::RunEnd::TimeLimit: case ersa::RunEnd::StepLimit: run_failure = Outcome::Timeout; break;
    case ersa::RunEnd::PhysicsFault: run_failure = Outcome::PhysicsFault; break;
    case ersa::RunEnd::MoveFailed:
      run_failure = move == ersa::MoveOutcome::Collision     ? Outcome::Collision
                    : move == ersa::MoveOutcome::Unreachable ? Outcome::Unreachable
                                                             : Outcome::Timeout;
      break;
    default: break;
  }
  for (std::size_t k = 0; k < schedule.size(); ++k) {
    ObjectVerdict v;
    v.arrival = int(k);
    v.class_name = schedule[k].class_name;
    const task::RoleConfig* role = s_->role_of_class(v.class_name);
    if (role) v.role = role->name, v.kind = role->kind;
    const world::FixtureConfig* fixture = role ? s_->find_fixture(role->fixture) : nullptr;
    const bool dip = v.kind == task::RoleKind::DipAndReturn, place = v.kind == task::RoleKind::PlaceOnFirstFree;
    const Track* t = nullptr;
    for (const auto& tr : tracks_)
      if (tr.arrival == int(k)) t = &tr;
    if (!t) {
      v.outcome = run_failure ? *run_failure : Outcome::NotArrived;
      v.detail = "the run ended before it arrived";
      rep.objects.push_back(v);
      continue;
    }
    v.id = t->id;
    Eigen::Isometry3d X = t->X_last;
    double speed = t->speed;
    if (!t->removed)
      if (auto o = w.object(t->id)) X = o->X_world_object, speed = o->v_world.norm();
    const bool still_held = held == t->id || t->held;
    v.grasped = t->grasped;
    v.dipped = t->dipped;
    v.dip_depth_mm = 1000 * t->dip_depth;
    v.released = t->grasped && !still_held;
    // At rest and released only when nothing of the robot touches it and it lies on something
    // (a cylinder carried up on an open finger is neither at rest nor released).
    world::BodyKind below = world::BodyKind::None;
    if (t->removed) {
      v.at_rest = speed < cfg_.rest_speed;
      below = t->kind == task::RoleKind::DeliverInto ? world::BodyKind::Container : world::BodyKind::Table;  // where the attendant takes objects from
    } else {
      const RestState r = rest_state(w, t->id, cfg_);
      v.touching_robot = r.touching_robot;
      v.released = v.released && !r.touching_robot;
      v.at_rest = r.at_rest;
      below = r.below;
    }
    v.rests_on = surface_name(below);
    const bool on_floor = !t->removed && below == world::BodyKind::Floor && v.at_rest;
    const double tilt = tilt_of(X.linear());
    v.upright = tilt <= cfg_.upright_tolerance;
    v.X_pickup = t->X_pickup;
    v.X_final = X;
    v.expected_cross = t->expected_cross;
    bool ok = false;
    bool inside = false;  // deliver_into: over the fixture's footprint, below its rim
    if (dip) {
      v.position_error_mm = 1000 * (X.translation() - t->X_pickup.translation()).norm();
      v.rotation_error_deg = 180 / M_PI * symmetric_rotation_distance(t->X_pickup.linear(), X.linear(), t->symmetry);
      ok = v.grasped && v.dipped && v.released && v.at_rest && v.upright && !t->dropped &&
           v.position_error_mm <= 1000 * cfg_.dip_position_tolerance && v.rotation_error_deg <= 180 / M_PI * cfg_.dip_rotation_tolerance;
    } else if (place) {
      v.rotation_error_deg = 180 / M_PI * tilt;
      if (t->expected_cross >= 0 && fixture) {
        const Eigen::Vector2d cr = world::mark_xy(*fixture, std::size_t(t->expected_cross));
        v.position_error_mm = 1000 * std::hypot(X.translation().x() - cr.x(), X.translation().y() - cr.y());
      }
      ok = v.grasped && v.released && v.at_rest && v.upright && !t->dropped && t->expected_cross >= 0 &&
           v.position_error_mm <= 1000 * cfg_.place_position_tolerance;
    } else {
      v.rotation_error_deg = 180 / M_PI * tilt;
      // Taken away by the attendant (take_away) only once it rested inside: X is where it rested.
      inside = fixture && world::over_footprint(*fixture, X.translation()) && X.translation().z() < fixture->rim_height;
      ok = v.grasped && v.released && v.at_rest && inside;
    }
    const bool unfinished = !t->grasped || still_held;
    // Place object with no free cross (at its release; never released: at the end): the study's
    // rule has no answer, so it is not counted (docs/scoring.md, "When every cross is occupied").
    int free_cross = t->expected_cross;
    if (place && !t->released_once) free_cross = first_free_mark(w, fixture, t->id);
    const bool no_free_cross = place && free_cross < 0 && (t->released_once || !run_failure);
    if (no_free_cross) {
      v.outcome = Outcome::NoFreeCross;
      v.counted = false;
      v.detail = "every cross was occupied; ended on the " + v.rests_on + " at (" + std::to_string(X.translation().x()) + ", " +
                 std::to_string(X.translation().y()) + ", " + std::to_string(X.translation().z()) + ")";
    } else if (ok) {
      v.outcome = Outcome::Correct;
    } else if (on_floor) {
      v.outcome = Outcome::OnFloor;
      v.detail = "on the floor at (" + std::to_string(X.translation().x()) + ", " + std::to_string(X.translation().y()) + ")";
    } else if (t->dropped && !(v.kind == task::RoleKind::DeliverInto && inside)) {
      v.outcome = Outcome::Dropped;
      v.detail = t->drop_detail;
    } else if (!v.upright && v.kind != task::RoleKind::DeliverInto) {
      v.outcome = Outcome::Dropped;
      v.detail = "fell over (tilt " + std::to_string(int(std::lround(v.rotation_error_deg))) + " deg)";
    } else if (unfinished && run_failure) {
      v.outcome = *run_failure;
      v.detail = t->grasped ? "still held when the run ended" : "not grasped when the run ended";
    } else if (!t->grasped) {
      v.outcome = Outcome::NotHandled;
      v.detail = "never grasped";
    } else if (still_held || v.touching_robot) {
      v.outcome = dip ? Outcome::NotReturned : Outcome::NotPlaced;
      v.detail = still_held ? "still held when the run ended" : "let go but still touching the gripper when the run ended";
    } else if (!v.at_rest) {
      v.outcome = dip ? Outcome::NotReturned : Outcome::NotPlaced;
      const double gap = w.gap_below(t->id);
      v.detail = speed >= cfg_.rest_speed ? "still moving when the run ended"
                 : std::isfinite(gap)     ? "released but not resting on anything (bottom " + std::to_string(int(std::lround(1000 * gap))) +
                                                " mm above the " + v.rests_on + ")"
                                          : "released with nothing below it";
    } else if (dip) {
      v.outcome = t->dipped ? Outcome::NotReturned : Outcome::NotDipped;
      v.detail = t->dipped ? "put down away from its pickup pose"
                           : "deepest " + std::to_string(int(std::lround(v.dip_depth_mm))) + " mm below the rim";
    } else if (place) {
      v.outcome = Outcome::WrongTarget;
      v.detail = t->expected_cross >= 0 ? "expected cross " + std::to_string(t->expected_cross) : "no cross was free";
    } else {
      v.outcome = Outcome::WrongTarget;
      v.detail = "ended outside '" + (fixture ? fixture->name : std::string("?")) + "' on the " + v.rests_on;
    }
    if (v.outcome == Outcome::Correct) ++rep.objects_correct;
    if (!v.counted) ++rep.objects_not_counted;
    rep.objects.push_back(v);
  }
  rep.objects_total = int(rep.objects.size()) - rep.objects_not_counted;
  return rep;
}

}  // namespace study
