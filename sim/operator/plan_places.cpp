#include "operator/plan_places.hpp"

#include <cmath>
#include <sstream>

#include "operator/guiding_driver.hpp"
#include "world/world.hpp"

namespace ersa::op {

Eigen::Isometry3d X_world_rectangle(const task::Scenario& s) { return world::X_world_fixture(s.arrival_area()); }

static Eigen::Vector3d fixture_place(const world::FixtureConfig& f, const PlaceRef& p) {
  switch (f.kind) {
    case world::FixtureKind::Marks: {
      const Eigen::Vector2d c = world::mark_xy(f, std::size_t(p.mark));
      return {c.x(), c.y(), p.xyz.z()};
    }
    case world::FixtureKind::Container:
      // An unturned container adds the offset to the rim centre: the numbers of a world layout exactly.
      if (f.yaw == 0.0) return world::rim_centre(f) + p.xyz;
      return world::rim_centre(f) + Eigen::AngleAxisd(f.yaw, Eigen::Vector3d::UnitZ()) * p.xyz;
    case world::FixtureKind::Area: return world::X_world_fixture(f) * p.xyz;
  }
  return p.xyz;
}

Eigen::Vector3d resolve_place(const PlaceRef& p, const task::Scenario& s, const Eigen::Isometry3d& X_world_object) {
  switch (p.frame) {
    case PlaceRef::Frame::World: return p.xyz;
    case PlaceRef::Frame::Object: return X_world_object.translation() + p.xyz;
    case PlaceRef::Frame::Fixture: return fixture_place(s.fixture(p.fixture), p);
    case PlaceRef::Frame::Table: return Eigen::Vector3d(s.table.center[0], s.table.center[1], 0.0) + p.xyz;
  }
  return p.xyz;
}

namespace {
// How far from a joint limit a plan place's posture must stay (docs/operator.md).
constexpr double kJointLimitMargin_rad = 2.0 * M_PI / 180.0;

std::string xyz_str(const Eigen::Vector3d& p) {
  std::ostringstream os;
  os.precision(3);
  os << std::fixed << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return os.str();
}
}  // namespace

ReachCheck check_plan_reachable(const Plan& plan, const task::Scenario& s, const robot::RobotModel& model,
                                const std::string& plan_file) {
  const Eigen::Isometry3d X_world_base = world::pose_of(s.robot.base);
  constexpr double kHeading = M_PI;  // the participant's gripper heading (virtual_operator.cpp)
  std::string fixture_list;
  for (const auto& f : s.fixtures) fixture_list += (fixture_list.empty() ? "" : ", ") + f.name;
  if (!plan.occupied_crosses.empty() || !plan.demonstration_crosses.empty()) {
    const auto* marks = s.find_fixture(plan.setup_marks);
    if (!marks || marks->kind != world::FixtureKind::Marks)
      return {false, plan_file + ": setup.marks: scenario '" + s.name + "' has no marks fixture '" + plan.setup_marks + "' (its fixtures: " + fixture_list + ")"};
    const int n = int(marks->positions.size());
    for (int c : plan.occupied_crosses)
      if (c < 0 || c >= n)
        return {false, plan_file + ": setup.occupied_crosses: cross " + std::to_string(c) + " does not exist in scenario '" + s.name + "' (" +
                           std::to_string(n) + " crosses)"};
    for (int c : plan.demonstration_crosses)
      if (c < 0 || c >= n)
        return {false, plan_file + ": setup.demonstration_crosses: cross " + std::to_string(c) + " does not exist in scenario '" + s.name +
                           "' (" + std::to_string(n) + " crosses)"};
  }
  // Every place's fixture exists in the scenario (and a mark only on marks).
  auto fixture_problem = [&](const PlaceRef& p, const std::string& what) -> std::string {
    if (p.frame != PlaceRef::Frame::Fixture) return "";
    const auto* f = s.find_fixture(p.fixture);
    const std::string at = plan_file + ":" + std::to_string(p.line) + ": " + what + ": ";
    if (!f) return at + "scenario '" + s.name + "' has no fixture '" + p.fixture + "' (its fixtures: " + fixture_list + ")";
    if ((f->kind == world::FixtureKind::Marks) != (p.mark >= 0))
      return at + "fixture '" + p.fixture + "' is " + (f->kind == world::FixtureKind::Marks ? "a row of marks: give mark and z" : "not a row of marks: give an offset");
    if (p.mark >= int(f->positions.size()) && f->kind == world::FixtureKind::Marks)
      return at + (p.fixture == "crosses" ? "cross " : "mark ") + std::to_string(p.mark) + " does not exist in scenario '" + s.name + "'";
    return "";
  };
  if (auto e = fixture_problem(plan.home_place, "home"); !e.empty()) return {false, e};
  for (const auto& pc : plan.cases)
    for (const auto& st : pc.steps) {
      if (st.at)
        if (auto e = fixture_problem(*st.at, "case '" + pc.name + "' step '" + (st.label.empty() ? to_string(st.action) : st.label) + "'"); !e.empty())
          return {false, e};
      for (const auto& d : st.demonstrate)
        if (d.at)
          if (auto e = fixture_problem(*d.at, "case '" + pc.name + "' step '" + to_string(d.action) + "' (demonstrated second iteration)"); !e.empty())
            return {false, e};
    }
  // Reachable with room to move: a posture on a joint limit (e.g. the elbow fully bent for a
  // set-down near the base) can be guided to, but no straight line can start or end there.
  std::string limit_note;
  auto reachable = [&](const Eigen::Vector3d& p, double yaw) {
    const auto q = guiding_posture(model, X_world_base, p, yaw);
    if (!q) {
      limit_note = "no inverse kinematics solution";
      return false;
    }
    for (int j = 0; j < 7; ++j)
      if ((*q)[j] - model.q_lower()[j] < kJointLimitMargin_rad || model.q_upper()[j] - (*q)[j] < kJointLimitMargin_rad) {
        limit_note = "joint " + std::to_string(j + 1) + " within " + std::to_string(int(std::lround(kJointLimitMargin_rad * 180 / M_PI))) +
                     " deg of its limit";
        return false;
      }
    return true;
  };
  auto fail = [&](int line, const std::string& what, const Eigen::Vector3d& p) {
    return ReachCheck{false, plan_file + ":" + std::to_string(line) + ": " + what + " at " + xyz_str(p) +
                                 " is out of the arm's reach in scenario '" + s.name + "' (" + limit_note +
                                 "; the layout puts it there: move that element within the arm's reach)"};
  };
  const Eigen::Vector3d home = resolve_place(plan.home_place, s);
  if (!reachable(home, kHeading)) return fail(plan.home_place.line, "home", home);
  // Objects may arrive anywhere in the rectangle (within the arrival offsets): check its corners.
  const auto& a = s.arrivals;
  const Eigen::Isometry3d X_rect = X_world_rectangle(s);
  std::vector<Eigen::Isometry3d> objects;
  for (int sx : {-1, 0, 1})
    for (int sy : {-1, 0, 1}) {
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      double h = 0;
      for (const auto& cls : s.object_classes) h = std::max(h, 0.5 * cls.height());
      X.translation() = X_rect * Eigen::Vector3d(sx * a.position_range[0], sy * a.position_range[1], h);
      objects.push_back(X);
    }
  auto check_step = [&](const PlanCase& pc, const PlanStep& st, const std::string& suffix) -> ReachCheck {
    if (!st.at) return {};
    const std::string what = "case '" + pc.name + "' step '" + (st.label.empty() ? to_string(st.action) : st.label) + "'" + suffix;
    if (st.at->frame == PlaceRef::Frame::Object) {
      for (const auto& X : objects) {
        const Eigen::Vector3d p = resolve_place(*st.at, s, X);
        if (!reachable(p, kHeading)) return fail(st.line, what + " (object near the rectangle's edge)", p);
      }
    } else if (st.at->mark >= 0) {
      // A taught loop over the marks does this step at every mark, not only at the plan's.
      for (int k = 0; k < int(s.fixture(st.at->fixture).positions.size()); ++k) {
        PlaceRef at = *st.at;
        at.mark = k;
        const Eigen::Vector3d p = resolve_place(at, s);
        if (!reachable(p, kHeading))
          return fail(st.line, what + (k == st.at->mark ? std::string() : std::string(" (done at ") + (st.at->fixture == "crosses" ? "cross " : "mark ") + std::to_string(k) + " by the loop)"), p);
      }
    } else {
      const Eigen::Vector3d p = resolve_place(*st.at, s);
      if (!reachable(p, kHeading)) return fail(st.line, what, p);
    }
    return {};
  };
  for (const auto& pc : plan.cases)
    for (const auto& st : pc.steps) {
      if (ReachCheck r = check_step(pc, st, ""); !r.ok) return r;
      for (const auto& d : st.demonstrate)
        if (ReachCheck r = check_step(pc, d, " (demonstrated second iteration)"); !r.ok) return r;
    }
  return {};
}

}  // namespace ersa::op
