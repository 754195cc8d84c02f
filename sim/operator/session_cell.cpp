#include "operator/session_cell.hpp"

#include <stdexcept>

namespace ersa::op {

SessionCell::SessionCell(const task::Scenario& scenario, const SessionSettings& settings, std::uint64_t seed,
                         LivePort::OnMotion on_motion) {
  auto w = world::World::create(scenario);
  if (!w) throw std::runtime_error(w.error().message);
  world = std::move(*w);
  task = std::make_unique<::task::TaskRun>(*world, scenario);
  port = std::make_unique<world::CellRobotPort>(*world, settings.motion);
  cell::CellPerceptionConfig pc = settings.perception;
  pc.seed = seed;
  perception = std::make_unique<cell::CellPerception>(*world, pc);
  live = std::make_unique<LivePort>(*world, *port, std::move(on_motion));
  session = std::make_unique<ProgrammingSession>(*live, *perception, world->robot_model(), world->X_world_base(), settings.session);
}

}  // namespace ersa::op
