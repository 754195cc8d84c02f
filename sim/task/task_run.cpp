#include "task/task_run.hpp"

#include <stdexcept>

#include "world/world.hpp"

namespace task {

TaskRun::TaskRun(world::World& w, const Scenario& scenario) : world_(w), scenario_(scenario), arrivals_(scenario_) {
  for (const auto& f : scenario_.fixtures)
    if (f.kind == world::FixtureKind::Marks)
      for (int k : f.occupied) place_on_mark(world_, f, k);
  rule_ = world_.add_after_step([this](world::World& ww) { arrivals_.update(ww); });
}

TaskRun::~TaskRun() { world_.remove_after_step(rule_); }

int place_on_mark(world::World& w, const world::FixtureConfig& marks, int k) {
  const auto* cls = w.cell().find_class(marks.occupied_class);
  if (!cls || k < 0 || k >= int(marks.positions.size()))
    throw std::runtime_error("place_on_mark: '" + marks.name + "' has no mark " + std::to_string(k) + " or no class '" + marks.occupied_class + "'");
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const Eigen::Vector2d p = world::mark_xy(marks, std::size_t(k));
  X.translation() = Eigen::Vector3d(p.x(), p.y(), 0.5 * cls->height() + 0.0005);  // just above the table top (z = 0)
  return w.spawn_object(cls->name, X);
}

}  // namespace task
