// The arrival schedule and the attendant, driven by simulated time and ground truth:
// - the next object appears in the arrival rectangle once the rectangle has been clear for
//   `delay` seconds (the first one after `first_delay`);
// - a dip object that was lifted, put back in the rectangle and released is taken away once it
//   rests and the gripper is clear (after `settle_time`); a placed object stays where it is;
// - while a picked dip object is away, the rectangle stays reserved for its return, and no
//   object is put down under the gripper (TCP within gripper_clear_distance, below 0.3 m).
// Poses and random classes come from std::mt19937_64 seeded by random_seed and arrivals.seed.
// The world runs update() after each of its steps once a TaskRun (task_run.hpp) installs it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "task/scenario.hpp"

namespace world {
class World;
}

namespace task {

struct PlannedArrival {
  std::string class_name;
  double x = 0, y = 0, yaw = 0;
};

struct ArrivalEvent {
  enum class Kind { Arrived, Removed };
  double t = 0;
  Kind kind = Kind::Arrived;
  int object_id = -1;
  std::string class_name;
};

class Arrivals {
 public:
  explicit Arrivals(const Scenario& s);  // s must outlive it
  const std::vector<PlannedArrival>& schedule() const { return schedule_; }
  const std::vector<ArrivalEvent>& events() const { return events_; }
  std::size_t arrived() const { return next_; }
  bool rectangle_clear() const { return clear_; }
  void update(world::World& w);  // once per step, after the physics
  // An object someone other than the schedule put in the rectangle (the researcher handing a lost
  // object back) is attended like an arrival: while it is away the rectangle stays reserved for
  // it, and a dip object put back is taken away. Does not advance the schedule. False: no such object.
  bool attend(const world::World& w, int id);

 private:
  bool returns_to_pickup(const std::string& class_name) const;
  const world::FixtureConfig* emptied_fixture(const std::string& class_name) const;
  struct Tracked {
    int id;
    bool returns = false;  // its role brings it back to where it was picked (RoleKindInfo::returns_to_pickup)
    const world::FixtureConfig* empties = nullptr;  // deliver_into with take_away: the fixture the attendant empties
    double rest_z;
    bool lifted = false;
    double settled_since = -1;
  };
  const Scenario* s_;
  std::vector<PlannedArrival> schedule_;
  std::vector<ArrivalEvent> events_;
  std::vector<Tracked> tracked_;  // objects that arrived and are still in the world
  std::size_t next_ = 0;
  bool clear_ = true;
  double clear_since_ = 0.0;
};

}  // namespace task
