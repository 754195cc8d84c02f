// The task checker: follows every arrived object from physics ground truth, step by step, and
// judges it at the end of the run by the rule kind of its class's role (task/roles.hpp; criteria:
// docs/scoring.md, "Task checker", and docs/tasks.md):
//   dip_and_return:      grasped; while held its bottom went at least the role's depth below the
//                        fixture's rim with its centre over the inner footprint; at the end at rest,
//                        upright, released, within 10 mm / 10 deg (symmetry-aware) of its pickup pose.
//   place_on_first_free: at rest, upright, released, centre within 15 mm (xy) of the fixture's first
//                        mark that was free at the moment it was released.
//   deliver_into:        grasped, released, at rest with its centre over the fixture's inner
//                        footprint below its rim.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ersa/interpreter.hpp"
#include "task/arrivals.hpp"
#include "task/scenario.hpp"
#include "world/world.hpp"

namespace world {
class World;
}

namespace study {

enum class Outcome {
  Correct,
  Dropped,       // released or lost with its bottom above the table, or fell over
  WrongTarget,   // place object at rest somewhere other than the expected cross
  NotReturned,   // dip object dipped and put down, but not back at its pickup pose
  NotDipped,     // dip object put back without going deep enough into the container
  NotPlaced,     // still held (or never put down) when the run ended normally
  NotHandled,    // never grasped although the run ended normally (final / idle)
  NotArrived,    // scheduled, but the run ended before it arrived
  Collision,     // unfinished when the run ended on a collision
  Unreachable,   // unfinished when the run ended on an unreachable move
  ProgramError,  // unfinished when the run ended on a program error
  Timeout,       // unfinished when the run ended on a move timeout or the time limit
  OnFloor,       // ended on the floor, off the table (put down past the edge, knocked or dropped off)
  NoFreeCross,   // place object with every cross occupied when it was released (or at the end): not counted
  PhysicsFault,  // unfinished when the run ended on a physics fault (docs/physics.md#physics-faults)
};
// The names of result.json (the declarations read and write them; to_string uses them too).
constexpr auto enum_table(Outcome) {
  using O = Outcome;
  return std::array{std::pair{O::Correct, "correct"},         std::pair{O::Dropped, "dropped"},
                    std::pair{O::WrongTarget, "wrong_target"}, std::pair{O::NotReturned, "not_returned"},
                    std::pair{O::NotDipped, "not_dipped"},     std::pair{O::NotPlaced, "not_placed"},
                    std::pair{O::NotHandled, "not_handled"},   std::pair{O::NotArrived, "not_arrived"},
                    std::pair{O::Collision, "collision"},      std::pair{O::Unreachable, "unreachable"},
                    std::pair{O::ProgramError, "program_error"}, std::pair{O::Timeout, "timeout"},
                    std::pair{O::OnFloor, "on_floor"},         std::pair{O::NoFreeCross, "no_free_cross"}};
}
std::string_view to_string(Outcome o);

struct CheckerConfig {
  double dip_position_tolerance = 0.010;                  // m
  double dip_rotation_tolerance = 10.0 * M_PI / 180.0;    // rad
  double place_position_tolerance = 0.015;                // m (xy)
  double upright_tolerance = 10.0 * M_PI / 180.0;         // rad of tilt
  double drop_height = 0.015;   // m: released with the bottom higher above the table = dropped
  double rest_speed = 0.005;    // m/s
  double cross_free_radius = 0.03;  // m: a cross with an object centre this close is occupied
  // Released and at rest only with nothing of the robot touching it and its bottom within this of
  // the surface straight below its centre (a ray down: table, container, another object, floor).
  double rest_gap = 0.003;          // m
  double cross_object_max_z = 0.1;  // m: ... and its centre lower than this (not one carried over it)
  int release_steps = 30;           // not held this many physics steps in a row = released (pad contact flickers)

  template <class V>
  void describe(V& v) {
    v("dip_position_tolerance", dip_position_tolerance, {.unit = "m", .min = 0, .doc = "a dip object back within this of where it was picked up"});
    v("dip_rotation_tolerance", dip_rotation_tolerance, {.unit = "rad", .min = 0, .max = 3.2, .doc = "... and within this rotation (symmetry-aware)"});
    v("place_position_tolerance", place_position_tolerance, {.unit = "m", .min = 0, .doc = "a place object within this (xy) of the expected cross"});
    v("upright_tolerance", upright_tolerance, {.unit = "rad", .min = 0, .max = 1.6, .doc = "tilt below this is upright"});
    v("drop_height", drop_height, {.unit = "m", .min = 0, .doc = "released with the bottom higher than this above the table: dropped"});
    v("rest_speed", rest_speed, {.unit = "m/s", .min = 0, .min_open = true, .doc = "below this an object is at rest"});
    v("cross_free_radius", cross_free_radius, {.unit = "m", .min = 0, .doc = "a cross with an object centre this close is occupied"});
    v("cross_object_max_z", cross_object_max_z, {.unit = "m", .min = 0, .doc = "... when that centre is lower than this"});
    v("release_steps", release_steps, {.min = 1, .max = 100000, .doc = "physics steps not held in a row before an object counts as released"});
    v("rest_gap", rest_gap, {.unit = "m", .min = 0, .doc = "at rest only with nothing of the robot touching it and its bottom within this of the surface below"});
  }
};

// An object "at rest, released" by the checker's definition: slower than rest_speed, not held,
// touching no robot body, its bottom within rest_gap of the surface below. The image cross-check
// uses it too, with upright_tolerance, so the two cannot disagree on what "resting" means.
struct RestState {
  bool at_rest = false;       // all of the below
  bool slow = false, touching_robot = false;
  double gap = 0;             // m from the bottom to the surface below (+inf: nothing below)
  double tilt = 0;            // rad from upright
  world::BodyKind below = world::BodyKind::None;
};
RestState rest_state(const world::World& w, int object_id, const CheckerConfig& cfg = {});
// Resting upright on the table top (not the floor, not another object, not the container).
bool resting_upright_on_table(const world::World& w, int object_id, const CheckerConfig& cfg = {});

struct ObjectVerdict {
  int id = -1;                 // world object id (-1 when it never arrived)
  int arrival = -1;            // index in the schedule
  std::string class_name;
  std::string role;             // the role's name (scenario `roles`)
  task::RoleKind kind = task::RoleKind::PlaceOnFirstFree;
  Outcome outcome = Outcome::NotArrived;
  std::string detail;
  double position_error_mm = -1;  // dip: to the pickup pose; place: xy to the expected cross (-1: n/a)
  double rotation_error_deg = -1; // dip: to the pickup pose (symmetry-aware); place: tilt
  bool grasped = false, dipped = false, released = false, upright = false, at_rest = false;
  double dip_depth_mm = 0;     // deepest bottom below the rim while inside the footprint and held
  int expected_cross = -1;     // place: first free cross from the right at release
  bool counted = true;         // false for no_free_cross: neither for nor against the program
  bool touching_robot = false; // at the end
  std::string rests_on;        // at the end: table, container, object, floor, none
  std::optional<Eigen::Isometry3d> X_pickup, X_final;
};

struct TaskReport {
  int objects_total = 0;
  int objects_correct = 0;
  std::vector<ObjectVerdict> objects;
  int objects_not_counted = 0;  // no_free_cross
  // Per class: how many arrived / correct (for "at least one object type handled correctly").
  bool all_correct() const { return objects_total > 0 && objects_correct == objects_total; }
  bool class_handled(const std::string& class_name) const;  // every object of it correct, at least one
};

class TaskChecker {
 public:
  // Follows the objects of `arrivals` (its schedule and events), which must outlive the checker.
  TaskChecker(const task::Scenario& scenario, const task::Arrivals& arrivals, CheckerConfig config = {});
  // After every physics step. Cheap; allocates only when an object appears.
  void observe(const world::World& w);
  // Judges every scheduled object; `end` and `move` say how the run ended.
  TaskReport finish(const world::World& w, ersa::RunEnd end, ersa::MoveOutcome move) const;

 private:
  struct Track {
    int id = -1, arrival = -1;
    std::string class_name;
    task::RoleKind kind = task::RoleKind::PlaceOnFirstFree;
    const world::FixtureConfig* fixture = nullptr;  // the role's
    double depth = 0;                               // dip_and_return
    double half_height = 0.02;
    double symmetry = 0;  // 0 continuous, else the period
    bool grasped = false, held = false, dipped = false, dropped = false, removed = false, released_once = false;
    int unheld_steps = 0;
    double release_bottom = 0;
    int release_cross = -1;
    double dip_depth = 0;
    int expected_cross = -1;
    std::string drop_detail;
    Eigen::Isometry3d X_pickup = Eigen::Isometry3d::Identity(), X_last = Eigen::Isometry3d::Identity();
    double speed = 0;
  };
  Track* find(int id);
  int first_free_mark(const world::World& w, const world::FixtureConfig* marks, int except_id) const;

  const task::Scenario* s_;
  const task::Arrivals* arrivals_;
  CheckerConfig cfg_;
  std::vector<Track> tracks_;
  std::size_t events_seen_ = 0;
};

// Rotation distance with the class's yaw symmetry (0: continuous, only the tilt counts).
double symmetric_rotation_distance(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b, double symmetry);

}  // namespace study
