// The cell a live programming session runs in, set up one way for the virtual operator
// (virtual_operator.hpp) and the training page (train/train_session.hpp): the world, the task
// on it (arrivals, attendant), the cell's robot port and its live wrapper (LivePort: guiding
// mode off while the robot moves by itself), the wrist-camera perception and the programming
// session. The members are built in this order and destroyed in the reverse: each refers only
// to those above it.
#pragma once

#include <cstdint>
#include <memory>

#include "cell/cell_perception.hpp"
#include "ersa/session_log.hpp"
#include "operator/live_port.hpp"
#include "operator/programming_session.hpp"
#include "operator/session_settings.hpp"
#include "task/scenario.hpp"
#include "task/task_run.hpp"
#include "world/cell_robot_port.hpp"
#include "world/world.hpp"

namespace ersa::op {

struct SessionCell {
  // `seed`: the perception's (a session's seed). `on_motion`: as LivePort's. Throws
  // std::runtime_error when the scenario's world cannot be built.
  SessionCell(const task::Scenario& scenario, const SessionSettings& settings, std::uint64_t seed, LivePort::OnMotion on_motion);
  SessionCell(const SessionCell&) = delete;
  SessionCell& operator=(const SessionCell&) = delete;

  std::unique_ptr<world::World> world;
  std::unique_ptr<::task::TaskRun> task;
  std::unique_ptr<world::CellRobotPort> port;
  std::unique_ptr<cell::CellPerception> perception;
  std::unique_ptr<LivePort> live;
  std::unique_ptr<ProgrammingSession> session;
};

// DIR/session.jsonl opened with its header (DIR created): the session log of a teach session
// (`source` simulated) and of a training session (trainee). `extra`: more header fields. Throws
// std::runtime_error naming the file when it cannot be written.
std::unique_ptr<session::SessionWriter> open_session_log(const std::string& dir, double rate_hz, const std::string& scenario,
                                                          std::uint64_t seed, const std::string& source,
                                                          const nlohmann::json& extra = nlohmann::json::object());

}  // namespace ersa::op
