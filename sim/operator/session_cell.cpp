#include "operator/session_cell.hpp"

#include <filesystem>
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

std::unique_ptr<session::SessionWriter> open_session_log(const std::string& dir, double rate_hz, const std::string& scenario,
                                                          std::uint64_t seed, const std::string& source, const nlohmann::json& extra) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir + ": cannot create: " + ec.message());
  session::Header h;
  h.rate_hz = rate_hz;
  h.scenario = scenario;
  h.seed = seed;
  h.source = source;
  h.extra = extra;
  auto wr = session::SessionWriter::open(dir + "/session.jsonl", h);
  if (!wr) throw std::runtime_error(wr.error().message);
  return std::make_unique<session::SessionWriter>(std::move(*wr));
}

}  // namespace ersa::op
