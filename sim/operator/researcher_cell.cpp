#include "operator/researcher_cell.hpp"

#include <algorithm>
#include <cmath>

#include "operator/arrival_rectangle.hpp"
#include "task/task_run.hpp"

namespace ersa::op {

bool near_mark(const world::World& w, const world::FixtureConfig& marks, const world::ObjectState& o, int k, double radius_m) {
  const Eigen::Vector2d c = world::mark_xy(marks, std::size_t(k));
  const Eigen::Vector3d p = o.X_world_object.translation();
  return w.held_object() != o.id && std::hypot(p.x() - c.x(), p.y() - c.y()) < radius_m && p.z() < 0.1;
}

void reset_marks(world::World& w, const world::FixtureConfig& marks, const world::FixtureConfig& area, std::vector<std::string>& notes) {
  const auto is_setup = [&](int k) { return std::find(marks.occupied.begin(), marks.occupied.end(), k) != marks.occupied.end(); };
  for (const auto& o : w.objects()) {
    const Eigen::Vector3d p = o.X_world_object.translation();
    if (inside_rectangle(area, p)) continue;  // an arrival, not the participant's
    bool keep = true;
    for (std::size_t k = 0; k < marks.positions.size() && keep; ++k)
      if (near_mark(w, marks, o, int(k), kCrossClearRadius_m) && !(is_setup(int(k)) && on_mark(w, marks, o, int(k)))) keep = false;
    if (!keep) {
      w.remove_object(o.id);
      notes.push_back("researcher cleared object " + std::to_string(o.id) + " from the " + marks.name);
    }
  }
  for (std::size_t k = 0; k < marks.positions.size(); ++k) {
    if (!is_setup(int(k))) continue;
    bool occupied = false;
    for (const auto& o : w.objects()) occupied = occupied || on_mark(w, marks, o, int(k));
    if (!occupied) {
      ::task::place_on_mark(w, marks, int(k));
      notes.push_back("researcher put the setup cube back on cross " + std::to_string(k));
    }
  }
}

void occupy_marks(world::World& w, const world::FixtureConfig& marks, const std::vector<int>& ks, std::vector<std::string>& notes) {
  for (int k : ks) {
    bool occupied = false;
    for (const auto& o : w.objects()) occupied = occupied || on_mark(w, marks, o, k);
    if (!occupied) {
      ::task::place_on_mark(w, marks, k);
      notes.push_back("researcher put a cube on cross " + std::to_string(k) + " for the demonstration");
    }
  }
}

void clear_marks(world::World& w, const world::FixtureConfig& marks, const std::vector<int>& ks) {
  for (int k : ks)
    for (const auto& o : w.objects())
      if (on_mark(w, marks, o, k)) w.remove_object(o.id);
}

bool clear_area_edge(world::World& w, const world::FixtureConfig& r, std::vector<std::string>& notes) {
  bool cleared = false;
  for (const auto& o : w.objects()) {
    const Eigen::Vector3d p = o.X_world_object.translation();
    const Eigen::Vector2d l = rectangle_local_abs(r, p);
    const bool near = l.x() < 0.5 * r.size[0] + kRectangleEdge_m && l.y() < 0.5 * r.size[1] + kRectangleEdge_m && p.z() < 0.1;
    if (near && !inside_rectangle(r, p) && w.held_object() != o.id) {
      w.remove_object(o.id);
      notes.push_back("researcher took object " + std::to_string(o.id) + " away from the rectangle's edge");
      cleared = true;
    }
  }
  return cleared;
}

void take_away_from_area(world::World& w, const world::FixtureConfig& area, const std::string& keep, std::vector<std::string>& notes) {
  const auto objects = w.objects();
  for (const int id : objects_to_take_away(area, objects, keep, w.held_object())) {
    const auto o = std::find_if(objects.begin(), objects.end(), [&](const auto& x) { return x.id == id; });
    w.remove_object(id);
    notes.push_back("researcher took the " + o->class_name + " object " + std::to_string(id) + " out of the rectangle (the case needs a " +
                    keep + " object)");
  }
}

int put_into_area(world::World& w, const world::FixtureConfig& r, const std::string& cls, std::vector<std::string>& notes) {
  const auto* c = w.cell().find_class(cls);
  if (!c) return -1;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(r.center[0], r.center[1], 0.5 * c->height() + 0.0005);
  X.linear() = Eigen::AngleAxisd(r.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const int id = w.spawn_object(cls, X);
  notes.push_back("no object arrived: the researcher put a " + cls + " object (" + std::to_string(id) + ") into the rectangle");
  return id;
}

}  // namespace ersa::op
