// What the simulated researcher does with their hands in the cell between a participant's steps:
// clears the marks before a case is taught again (and puts the set-up's objects back), occupies
// and clears the marks a loop is demonstrated over, takes objects away from the arrival area's
// edge or out of it, and puts an object into it when none arrives. Free functions over the world
// and the task's fixtures; every intervention is noted in `notes` (teach.json's notes).
#pragma once

#include <string>
#include <vector>

#include "task/scenario.hpp"
#include "world/world.hpp"

namespace ersa::op {

// A cube counts as on a mark within 3 cm of its centre; the researcher clears what lies within
// 6 cm (the study's crosses are 10 cm apart) unless it is in the arrival area.
inline constexpr double kOnCrossRadius_m = 0.03;
inline constexpr double kCrossClearRadius_m = 0.06;
// Beyond the arrival area's border, wider than the attendant's 2 cm keep-clear margin.
inline constexpr double kRectangleEdge_m = 0.05;

// Object o rests (not held, centre below 0.1 m) within radius_m (xy) of mark k of `marks`.
bool near_mark(const world::World& w, const world::FixtureConfig& marks, const world::ObjectState& o, int k, double radius_m);
inline bool on_mark(const world::World& w, const world::FixtureConfig& marks, const world::ObjectState& o, int k) {
  return near_mark(w, marks, o, k, kOnCrossRadius_m);
}

// Before a case is taught again: objects on or beside the marks are taken away, except those on
// the set-up's occupied marks, and a set-up mark that lost its object gets one. Objects in the
// arrival area are arrivals, not the participant's, and stay.
void reset_marks(world::World& w, const world::FixtureConfig& marks, const world::FixtureConfig& area, std::vector<std::string>& notes);
// Just before a loop is demonstrated twice: an object on each of `ks` (those free); after: none.
void occupy_marks(world::World& w, const world::FixtureConfig& marks, const std::vector<int>& ks, std::vector<std::string>& notes);
void clear_marks(world::World& w, const world::FixtureConfig& marks, const std::vector<int>& ks);
// Objects knocked to the arrival area's edge (outside what the participant takes as "in it", near
// enough that the attendant puts nothing beside them) are taken away. True when any was.
bool clear_area_edge(world::World& w, const world::FixtureConfig& area, std::vector<std::string>& notes);
// Every object resting in the area that is not of class `keep` and not held is taken out.
void take_away_from_area(world::World& w, const world::FixtureConfig& area, const std::string& keep, std::vector<std::string>& notes);
// An object of class `cls` in the middle of the area, turned with it; its id (-1: unknown class).
int put_into_area(world::World& w, const world::FixtureConfig& area, const std::string& cls, std::vector<std::string>& notes);

}  // namespace ersa::op
