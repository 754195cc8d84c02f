// The shipped reference program, run by the interpreter against the kinematic cell double.
#include "ersa_source_dir.hpp"
#include <gtest/gtest.h>

#include <random>

#include "ersa/interpreter.hpp"
#include "ersa/program_json.hpp"
#include "ersa/validator.hpp"
#include "kinematic_cell_support.hpp"
#include "program_builder_support.hpp"

using namespace ersa;
using namespace ersa::testing;

namespace {

const std::string kReference = std::string(ERSA_SOURCE_DIR) + "/scenarios/programs/dip_or_place.json";
constexpr double kCrossX = 0.30;
const double kCrossY[4] = {-0.30, -0.40, -0.50, -0.60};  // right to left

KinematicCellLayout study_layout() {
  KinematicCellLayout l;
  // X_tcp_camera of assets/robot/lwr4_2f85.urdf: 6 cm along TCP x, 5 cm behind the TCP, yaw 90 deg.
  l.X_tcp_camera.setIdentity();
  l.X_tcp_camera.translation() << 0.06, 0.0, -0.05;
  l.X_tcp_camera.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return l;
}

struct Outcome {
  RunResult run;
  std::vector<KinematicObject> objects;
};

Outcome run_reference(const std::vector<bool>& occupied, const std::vector<std::string>& arrivals, uint64_t seed) {
  auto program = load_program_file(kReference);
  EXPECT_TRUE(program) << program.error().message;
  KinematicCell cell(study_layout(), pose_at(0.4, 0.0, 0.6));
  for (int i = 0; i < 4; ++i)
    if (occupied[i]) cell.add_static_object("place", 0.02, {kCrossX, kCrossY[i], 0.02});
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> dx(-0.07, 0.07), dy(-0.05, 0.05), yaw(-M_PI, M_PI);
  for (const auto& cls : arrivals)
    cell.schedule_arrival(cls, cls == "dip" ? 0.03 : 0.02, {0.50 + dx(rng), 0.05 + dy(rng), cls == "dip" ? 0.03 : 0.02},
                          yaw(rng));
  ExecutionState st = make_execution_state(*program, cell.current_pose());
  RunOptions opt;
  opt.idle_timeout = 10.0;
  Outcome out;
  out.run = run(*program, st, cell, cell, opt);
  out.objects = cell.objects();
  return out;
}

}  // namespace

TEST(ReferenceProgram, LoadsAndValidatesWithoutFindings) {
  auto program = load_program_file(kReference);
  ASSERT_TRUE(program) << program.error().message;
  for (const auto& d : validate(*program)) {
    EXPECT_NE(d.severity, Severity::Error) << d.message;
    EXPECT_NE(d.severity, Severity::Warning) << d.message;
  }
  EXPECT_EQ(program->variables(), 1);
  EXPECT_EQ(program->inputs().size(), 3u);
}

class ReferenceProgramRun : public ::testing::TestWithParam<int> {};

TEST_P(ReferenceProgramRun, DipReturnsToPickupAndPlaceGoesToFirstFreeCrossFromRight) {
  const int pattern = GetParam();
  std::vector<bool> occupied(4);
  for (int i = 0; i < 4; ++i) occupied[i] = (pattern >> i) & 1;
  const int free = static_cast<int>(std::count(occupied.begin(), occupied.end(), false));
  std::vector<std::string> arrivals;
  for (int i = 0; i < free; ++i) {
    arrivals.push_back("dip");
    arrivals.push_back("place");
  }
  arrivals.push_back("dip");
  const Outcome out = run_reference(occupied, arrivals, 1000 + pattern);
  EXPECT_EQ(out.run.end, RunEnd::Idle) << out.run.message;

  std::vector<bool> taken = occupied;
  int dips = 0, places = 0;
  for (const KinematicObject& o : out.objects) {
    if (!o.grasped_once) continue;  // the cubes that stood on crosses from the start
    ASSERT_TRUE(o.X_world_final) << "object " << o.id << " (" << o.object_class << ") was not finished";
    if (o.object_class == "dip") {
      ++dips;
      EXPECT_TRUE(o.dipped) << "object " << o.id;
      EXPECT_LT(translation_distance(*o.X_world_final, o.X_world_pickup), 1e-9) << "object " << o.id;
      EXPECT_LT(rotation_distance(*o.X_world_final, o.X_world_pickup), 1e-9) << "object " << o.id;
    } else {
      ++places;
      int expect = 0;
      while (expect < 4 && taken[expect]) ++expect;
      ASSERT_LT(expect, 4);
      taken[expect] = true;
      const Eigen::Vector3d p = o.X_world_final->translation();
      EXPECT_NEAR(p.x(), kCrossX, 1e-6) << "object " << o.id;
      EXPECT_NEAR(p.y(), kCrossY[expect], 1e-6) << "object " << o.id << " expected cross " << expect;
      EXPECT_FALSE(o.dipped);
    }
  }
  EXPECT_EQ(dips, free + 1);
  EXPECT_EQ(places, free);
}

// Occupancy patterns (bit i = cross i from the right is occupied at the start).
INSTANTIATE_TEST_SUITE_P(Occupancy, ReferenceProgramRun, ::testing::Values(0b0000, 0b0001, 0b0011, 0b0101, 0b0110, 0b0111));
