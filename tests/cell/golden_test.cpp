// Golden images of the default scenario: each camera with the arm at its initial configuration
// (exactly what `ersa snapshot scenarios/dip_or_place.yaml --camera NAME` renders) and at the
// observation pose with a dip object in the rectangle and a place object on the rightmost cross;
// the wrist depth at the observation pose; and the comparator failing on a moved object.
// Refresh on purpose only: ERSA_UPDATE_GOLDEN=1 ctest --test-dir build/<dir> -R golden (docs/cameras.md).
#include "cell/cameras.hpp"
#include "cell/world_scene.hpp"
#include "cell_test_support.hpp"
#include "render/frame_io.hpp"
#include "render/image_compare.hpp"

#include <opencv2/imgcodecs.hpp>

#include <filesystem>

using namespace ersa;
using namespace ersa::cell;
using namespace ersa::cell::test;

namespace {

const std::string kGoldenDir = ERSA_GOLDEN_DIR;

std::string failure_dir() { return output_dir("golden-failures"); }

// The observation scene: arm at the observation pose, a dip object in the rectangle, a cube on
// the rightmost cross. `dip_shift` moves the dip object along world y (the comparator test).
std::unique_ptr<world::World> observation_world(double dip_shift = 0.0) {
  auto w = make_world();
  if (!put_tcp(*w, tcp_down(kObservation))) return nullptr;
  w->spawn_object("dip", at(0.51, 0.06 + dip_shift, 0.03));
  const auto& c0 = w->cell().fixture("crosses").positions[0];
  w->spawn_object("place", at(c0[0], c0[1], 0.02, 0.3));
  return w;
}

CameraFrame shoot(const world::World& w, const std::string& camera, bool depth = false) {
  WorldScene scene(w);
  const auto cams = cell_cameras(w.cell(), w.robot_model());
  CameraFrame f;
  render_camera(*renderer(), scene, *find_camera(cams, camera), depth, w.cell().random_seed, f);
  return f;
}

void expect_golden(const cv::Mat& actual, const std::string& name) {
  const auto g = render::check_golden(actual, kGoldenDir + "/" + name + ".png", failure_dir());
  EXPECT_TRUE(g.passed) << g.message;
  if (g.updated) std::cout << g.message << "\n";
}

}  // namespace

TEST(golden, StudyInitial) { expect_golden(shoot(*make_world(), "study").colour, "study_initial"); }
TEST(golden, WristInitial) { expect_golden(shoot(*make_world(), "wrist").colour, "wrist_initial"); }
TEST(golden, TopInitial) { expect_golden(shoot(*make_world(), "top").colour, "top_initial"); }

TEST(golden, StudyObservation) {
  auto w = observation_world();
  ASSERT_TRUE(w);
  expect_golden(shoot(*w, "study").colour, "study_observation");
}
TEST(golden, WristObservation) {
  auto w = observation_world();
  ASSERT_TRUE(w);
  expect_golden(shoot(*w, "wrist").colour, "wrist_observation");
}
TEST(golden, TopObservation) {
  auto w = observation_world();
  ASSERT_TRUE(w);
  expect_golden(shoot(*w, "top").colour, "top_observation");
}

// 16-bit millimetres with the D435 noise of the scenario's seed.
TEST(golden, WristObservationDepth) {
  auto w = observation_world();
  ASSERT_TRUE(w);
  const cv::Mat mm = render::depth_to_mm(shoot(*w, "wrist", true).depth);
  const std::string path = kGoldenDir + "/wrist_observation_depth.png";
  if (render::update_golden_requested()) {
    const char* ci = std::getenv("CI");
    ASSERT_FALSE(ci && *ci) << "ERSA_UPDATE_GOLDEN=1 refused: CI is set";
    render::write_png(path, mm);
    std::cout << "updated golden " << path << "\n";
    return;
  }
  const cv::Mat expected = cv::imread(path, cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(expected.empty()) << path << " missing; create it on purpose with ERSA_UPDATE_GOLDEN=1";
  ASSERT_EQ(expected.type(), CV_16UC1);
  const auto r = render::compare_depth_mm(expected, mm);
  if (!r.passed) {
    render::write_png(failure_dir() + "/wrist_observation_depth_actual.png", mm);
    render::write_png(failure_dir() + "/wrist_observation_depth_expected.png", expected);
  }
  EXPECT_TRUE(r.passed) << path << ": " << r.message << " (actual and expected written to " << failure_dir() << ")";
}

// The comparator on real cell frames: the dip object 1 cm further along y (across the study
// camera's view; along its line of sight 1 cm gives only RMS 2.1) must fail against the
// wrist and study goldens, and the failure must leave expected/actual/diff images behind.
TEST(comparator, MovedObjectFailsAgainstGolden) {
  auto w = observation_world(0.01);
  ASSERT_TRUE(w);
  for (const std::string cam : {"wrist", "study"}) {
    const cv::Mat golden = cv::imread(kGoldenDir + "/" + cam + "_observation.png", cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(golden.empty()) << "golden missing";
    const std::string dir = output_dir("comparator");
    const std::string name = "moved_" + cam;
    for (const char* suffix : {"_expected.png", "_actual.png", "_diff.png"}) std::filesystem::remove(dir + "/" + name + suffix);
    const auto r = render::compare_and_report(golden, shoot(*w, cam).colour, dir, name);
    EXPECT_FALSE(r.passed) << cam << ": a 1 cm move passed: " << r.message;
    std::cout << cam << ": " << r.message << "\n";
    for (const char* suffix : {"_expected.png", "_actual.png", "_diff.png"})
      EXPECT_TRUE(std::filesystem::exists(dir + "/" + name + suffix)) << name << suffix;
  }
  // And the unmoved scene passes against the same goldens (the test can fail both ways).
  auto w0 = observation_world();
  for (const std::string cam : {"wrist", "study"}) {
    const cv::Mat golden = cv::imread(kGoldenDir + "/" + cam + "_observation.png", cv::IMREAD_UNCHANGED);
    const auto r = render::compare_images(golden, shoot(*w0, cam).colour);
    EXPECT_TRUE(r.passed) << cam << ": " << r.message;
  }
}
