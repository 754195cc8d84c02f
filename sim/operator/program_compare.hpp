// Structural comparison of two programs (a taught one against the plan's reference, or a replay
// against the live session): same states and transitions in the same order, same inputs and
// update kinds, poses within a tolerance. Names are not compared (gestures carry no names).
#pragma once

#include <set>
#include <string>
#include <vector>

#include "ersa/program.hpp"

namespace ersa::op {

struct CompareTolerance {
  double position_m = 0.02;      // p-bar translation and taught positions
  double angle_rad = 0.15;       // p-bar rotation
  // The taught program's gripper heading relative to the reference's (rotation about the TCP z
  // axis): reference poses are compared as X Rz(h) (absolute, object-relative), Rz(h)^-1 X Rz(h)
  // (relative).
  double heading_rad = 0.0;
  // Reference states whose taught position is not compared (where the teaching story differs).
  std::set<std::string> skip_taught_position;
  // Compare taught positions only where the reference state was created by an absolute move (a
  // place fixed in the world). Elsewhere the place follows where the object lay or where the
  // loop stood when it was taught, which the update poses (always compared) already capture.
  bool world_fixed_positions_only = false;
};

struct CompareReport {
  bool same_structure = false;   // counts, from/to, inputs, update kinds and variables
  bool poses_within_tolerance = false;
  double max_position_error_m = 0, max_angle_error_rad = 0;
  std::vector<std::string> differences;
  bool ok() const { return same_structure && poses_within_tolerance; }
};

CompareReport compare_programs(const Program& mine, const Program& reference, const CompareTolerance& tol = {});

}  // namespace ersa::op
