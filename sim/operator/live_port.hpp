// The cell's robot port as a live programming session uses it (the virtual operator's and the
// training page's): while the robot moves or waits by itself the arm leaves guiding mode
// (friction motors off, position control) and goes back to it after. `on_motion(kind, starting)`
// tells the session's hand (the virtual operator lets go before a move; the training page shows
// "robot moving"). Faults of the inner port (a physics fault) pass through, so a RUN while
// programming ends on one as a run in the cell does.
#pragma once

#include <functional>
#include <string>

#include "ersa/ports.hpp"
#include "world/world.hpp"

namespace ersa::op {

class LivePort : public RobotPort {
 public:
  enum class Motion { Move, Wait };
  using OnMotion = std::function<void(Motion, bool starting)>;
  LivePort(world::World& w, RobotPort& inner, OnMotion on_motion) : w_(w), inner_(inner), on_motion_(std::move(on_motion)) {}
  Pose current_pose() const override { return inner_.current_pose(); }
  MoveOutcome move_to(const Pose& target) override {
    on_motion_(Motion::Move, true);
    w_.arm_hold();
    const MoveOutcome m = inner_.move_to(target);
    w_.arm_guiding();
    on_motion_(Motion::Move, false);
    return m;
  }
  double now() const override { return inner_.now(); }
  void wait(double s) override {
    on_motion_(Motion::Wait, true);
    w_.arm_hold();
    inner_.wait(s);
    w_.arm_guiding();
    on_motion_(Motion::Wait, false);
  }
  std::string fault() const override { return inner_.fault(); }

 private:
  world::World& w_;
  RobotPort& inner_;
  OnMotion on_motion_;
};

}  // namespace ersa::op
