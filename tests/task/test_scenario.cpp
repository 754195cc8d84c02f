// Scenario loader: the study cell loads, round-trips through YAML, the older sections read as the
// fixtures they describe, and every broken file in tests/task/data gives the error written in its first line ("# expect: ...").
#include "ersa_source_dir.hpp"
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "task/scenario_yaml.hpp"

namespace fs = std::filesystem;
using namespace task;
using world::CameraConfig;
using world::FixtureKind;
using world::PoseConfig;
using world::Shape;

namespace {
const std::string kRepo = ERSA_SOURCE_DIR;
}

TEST(Scenario, StudyCellLoads) {
  auto s = load_scenario_file(kRepo + "/scenarios/dip_or_place.yaml");
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_EQ(s->object_classes.size(), 2u);
  EXPECT_DOUBLE_EQ(s->arrival_area().center[0], 0.50);
  EXPECT_EQ(s->arrival_area().kind, FixtureKind::Area);
  EXPECT_DOUBLE_EQ(s->fixture("container").size[1], 0.14);
  ASSERT_EQ(s->fixture("crosses").positions.size(), 4u);
  EXPECT_DOUBLE_EQ(s->fixture("crosses").positions[0][1], -0.30);  // rightmost first
  ASSERT_EQ(s->roles.size(), 2u);
  EXPECT_EQ(s->role_of_class("dip")->kind, RoleKind::DipAndReturn);
  EXPECT_EQ(s->role_of_class("dip")->fixture, "container");
  EXPECT_DOUBLE_EQ(s->role_of_class("dip")->depth, 0.03);
  EXPECT_EQ(s->role_of_class("place")->kind, RoleKind::PlaceOnFirstFree);
  const auto* dip = s->find_class("dip");
  ASSERT_NE(dip, nullptr);
  EXPECT_EQ(dip->shape, Shape::Cylinder);
  EXPECT_DOUBLE_EQ(dip->mass, 0.08);
  EXPECT_TRUE(dip->symmetry.continuous);
  EXPECT_DOUBLE_EQ(s->physics.dt, 1e-3);
  EXPECT_EQ(s->physics.solver_iterations, 50);
}

TEST(Scenario, DefaultsEqualStudyFile) {
  // The file spells out the defaults: an empty document must give the same scenario.
  auto empty = load_scenario_string("version: 1\nrandom_seed: 1\n", "inline");
  auto file = load_scenario_file(kRepo + "/scenarios/dip_or_place.yaml");
  ASSERT_TRUE(empty && file);
  Scenario a = *empty, b = *file;
  b.arrivals.sequence = a.arrivals.sequence;  // the file lists a longer schedule
  EXPECT_TRUE(a == b) << scenario_to_yaml(a) << "\n----\n" << scenario_to_yaml(b);
}

TEST(Scenario, RoundTrip) {
  auto s = load_scenario_file(kRepo + "/scenarios/dip_or_place.yaml");
  ASSERT_TRUE(s);
  Scenario changed = *s;
  changed.physics.dt = 1.0 / 240.0;  // not exactly representable in short decimal
  changed.arrivals.mode = ArrivalsConfig::Mode::Random;
  changed.arrivals.seed = 12345678901234567ull;
  changed.fixture("crosses").occupied = {0, 2};
  changed.table.height = 0.75;                 // the room and a turned rectangle
  changed.fixture("rectangle").yaw = 0.3;
  changed.roles[0].depth = 0.04;
  CameraConfig wrist;
  wrist.name = "wrist";
  wrist.mount = world::CameraMount{"camera_link", {}};
  wrist.mount->pose.rpy = {0.1, -0.2, 0.3};
  CameraConfig study;
  study.name = "study";
  study.width = 1280;
  study.pose = PoseConfig{{1.5, 0.2, 1.1}, {0.0, 0.6, 3.0}};
  changed.cameras = {wrist, study};
  const std::string text = scenario_to_yaml(changed);
  auto back = load_scenario_string(text, "roundtrip");
  ASSERT_TRUE(back) << back.error().message << "\n" << text;
  EXPECT_TRUE(*back == changed) << text;
  EXPECT_EQ(scenario_to_yaml(*back), text);
  EXPECT_FALSE(*back == *s);  // the comparison can fail
}

// Arrival offsets are in the turned rectangle's own frame: along its long side they fit however it
// is turned (tests/task/data/object_over_turned_rectangle_corner.yaml is the refused other half).
TEST(Scenario, ArrivalOffsetsAlongATurnedRectanglesLongSideFit) {
  const std::string doc = "version: 1\narrival_rectangle: {size: [0.30, 0.10], yaw: 1.5707963267948966}\n"
                          "arrivals: {position_range: [0.10, 0.01]}\n";
  auto s = load_scenario_string(doc, "turned");
  ASSERT_TRUE(s) << s.error().message;
  auto wide = load_scenario_string("version: 1\narrival_rectangle: {size: [0.30, 0.10], yaw: 1.5707963267948966}\n"
                                   "arrivals: {position_range: [0.10, 0.04]}\n",
                                   "turned_wide");
  ASSERT_FALSE(wide);
  EXPECT_NE(wide.error().message.find("arrivals.position_range"), std::string::npos) << wide.error().message;
}

TEST(Scenario, MissingFile) {
  auto s = load_scenario_file("/nonexistent/x.yaml");
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("/nonexistent/x.yaml"), std::string::npos);
}

TEST(Scenario, BrokenFilesGiveTheirErrors) {
  int n = 0;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(kRepo + "/tests/task/data"))
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& p : files) {
    std::ifstream in(p);
    std::string first;
    std::getline(in, first);
    const std::string tag = "# expect: ";
    ASSERT_EQ(first.rfind(tag, 0), 0u) << p << " lacks an expect line";
    const std::string expect = first.substr(tag.size());
    auto s = load_scenario_file(p.string());
    ASSERT_FALSE(s) << p << " loaded but should fail with: " << expect;
    const std::string& msg = s.error().message;
    EXPECT_EQ(msg.rfind(p.string(), 0), 0u) << "error does not start with the file name: " << msg;
    // Where the expectation starts with line:column, it must follow the file name directly.
    const bool positioned = !expect.empty() && std::isdigit(static_cast<unsigned char>(expect[0]));
    const std::string want = positioned ? p.string() + ":" + expect : expect;
    EXPECT_NE(msg.find(want), std::string::npos) << "got:  " << msg << "\nwant: " << want;
    ++n;
  }
  EXPECT_GE(n, 25);
}

// A file in the older sections (arrival_rectangle, container with dip_depth, crosses) is the same
// scenario as the one that lists its fixtures and roles.
TEST(Scenario, OlderSectionsReadAsFixturesAndRoles) {
  const std::string legacy =
      "version: 1\narrival_rectangle: {center: [0.52, 0.06], size: [0.18, 0.12], yaw: 0.1}\n"
      "container: {center: [0.36, 0.41], inner_size: [0.15, 0.13], rim_height: 0.11, dip_depth: 0.035}\n"
      "crosses: {positions: [[0.3, -0.3], [0.3, -0.42]], size: 0.06, occupied: [1]}\n";
  const std::string listed =
      "version: 1\nfixtures:\n"
      "  - {name: rectangle, kind: area, center: [0.52, 0.06], size: [0.18, 0.12], yaw: 0.1}\n"
      "  - {name: crosses, kind: marks, positions: [[0.3, -0.3], [0.3, -0.42]], mark_size: 0.06, line_width: 0.005, occupied: [1], occupied_class: place}\n"
      "  - {name: container, kind: container, center: [0.36, 0.41], size: [0.15, 0.13], rim_height: 0.11, colour: [0.1, 0.65, 0.2]}\n"
      "roles:\n"
      "  - {name: dip, kind: dip_and_return, fixture: container, depth: 0.035}\n"
      "  - {name: place, kind: place_on_first_free, fixture: crosses}\n";
  auto a = load_scenario_string(legacy, "legacy");
  auto b = load_scenario_string(listed, "listed");
  ASSERT_TRUE(a) << a.error().message;
  ASSERT_TRUE(b) << b.error().message;
  EXPECT_TRUE(*a == *b) << scenario_to_yaml(*a) << "\n----\n" << scenario_to_yaml(*b);
  auto both = load_scenario_string(listed + "container: {center: [0.36, 0.41]}\n", "both");
  ASSERT_FALSE(both);
  EXPECT_NE(both.error().message.find("not both"), std::string::npos) << both.error().message;
}

// Every registered role kind is described (name, fixture kind, judge and attendant words), and
// the scenario's roles are refused with their field when they point at the wrong fixture.
TEST(Scenario, RoleKindsRegistered) {
  ASSERT_GE(role_kinds().size(), 3u);
  for (const auto& k : role_kinds()) {
    EXPECT_FALSE(k.name.empty());
    EXPECT_FALSE(k.judge.empty()) << k.name;
    EXPECT_EQ(find_role_kind(k.name), &k);
    EXPECT_EQ(ersa::fields::enum_name(k.kind), k.name);
  }
  EXPECT_EQ(find_role_kind("juggle"), nullptr);
  auto wrong = load_scenario_string("version: 1\nroles:\n  - {name: dip, kind: dip_and_return, fixture: crosses}\n"
                                    "  - {name: place, kind: place_on_first_free, fixture: crosses}\n", "wrong");
  ASSERT_FALSE(wrong);
  EXPECT_NE(wrong.error().message.find("wrong:3:"), std::string::npos) << wrong.error().message;
  EXPECT_NE(wrong.error().message.find("roles[0].fixture: a dip_and_return role needs a container fixture; 'crosses' is a marks"),
            std::string::npos) << wrong.error().message;
}
