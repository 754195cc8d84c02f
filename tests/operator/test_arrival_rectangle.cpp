// The arrival rectangle as the participant and the researcher see it (operator/arrival_rectangle.hpp),
// on constructed object lists: which objects count as in it, and which the researcher takes away
// when a case needs an object of one class. Sessions reach these through rare paths (a regrasp's
// leftover on the border: Repair.* in test_teach_repair.cpp), so the rules are checked here directly.
#include <gtest/gtest.h>

#include <cmath>

#include "operator/arrival_rectangle.hpp"

namespace ersa::op {
namespace {

world::ObjectState object(int id, const std::string& cls, double x, double y, double z) {
  world::ObjectState o;
  o.id = id;
  o.class_name = cls;
  o.X_world_object.translation() = Eigen::Vector3d(x, y, z);
  return o;
}

world::FixtureConfig rectangle(double yaw) {
  world::FixtureConfig r;
  r.center = {0.50, 0.05};
  r.size = {0.16, 0.12};
  r.yaw = yaw;
  return r;
}

// A point at (u, v) in the rectangle's own frame, in world coordinates.
Eigen::Vector2d at(const world::FixtureConfig& r, double u, double v) {
  return {r.center[0] + std::cos(r.yaw) * u - std::sin(r.yaw) * v, r.center[1] + std::sin(r.yaw) * u + std::cos(r.yaw) * v};
}

}  // namespace

TEST(ArrivalRectangle, TheCentreDecidesInsideAlongTheRectanglesOwnAxes) {
  for (const double yaw : {0.0, 0.6, -1.2}) {
    const auto r = rectangle(yaw);
    const Eigen::Vector2d in = at(r, 0.079, 0.059), out_x = at(r, 0.081, 0.0), out_y = at(r, 0.0, -0.061);
    EXPECT_TRUE(inside_rectangle(r, Eigen::Vector3d(in.x(), in.y(), 0.02))) << yaw;
    EXPECT_FALSE(inside_rectangle(r, Eigen::Vector3d(out_x.x(), out_x.y(), 0.02))) << yaw;
    EXPECT_FALSE(inside_rectangle(r, Eigen::Vector3d(out_y.x(), out_y.y(), 0.02))) << yaw;
    const Eigen::Vector2d l = rectangle_local_abs(r, Eigen::Vector3d(in.x(), in.y(), 0.0));
    EXPECT_NEAR(l.x(), 0.079, 1e-12);
    EXPECT_NEAR(l.y(), 0.059, 1e-12);
  }
}

// The leftover of a regrasp: a dip cylinder resting on the border (centre just inside, partly
// outside, where the program's camera does not report it) while the case needs a place object.
// The researcher takes it away, and only it: not the case's class, not what the gripper holds,
// not an object in the air or outside the rectangle.
TEST(ArrivalRectangle, TheResearcherTakesAwayWhatRestsInItOfAnotherClass) {
  for (const double yaw : {0.0, 0.6}) {
    const auto r = rectangle(yaw);
    const Eigen::Vector2d border = at(r, 0.075, 0.0), middle = at(r, 0.0, 0.0), corner = at(r, -0.06, 0.05),
                          outside = at(r, 0.0, 0.09);
    const std::vector<world::ObjectState> objects = {
        object(3, "dip", border.x(), border.y(), 0.03),     // the leftover on the border
        object(4, "place", middle.x(), middle.y(), 0.02),   // of the case's class
        object(5, "dip", corner.x(), corner.y(), 0.03),     // held by the gripper
        object(6, "dip", middle.x(), middle.y(), 0.10),     // carried above the rectangle
        object(7, "dip", outside.x(), outside.y(), 0.03),   // beside the rectangle
    };
    EXPECT_EQ(objects_to_take_away(r, objects, "place", 5), std::vector<int>({3})) << yaw;
    // Nothing held: the one in the corner goes too. A dip case keeps every dip object.
    EXPECT_EQ(objects_to_take_away(r, objects, "place", -1), std::vector<int>({3, 5})) << yaw;
    EXPECT_EQ(objects_to_take_away(r, objects, "dip", -1), std::vector<int>({4})) << yaw;
  }
}

}  // namespace ersa::op
