// No allocation per frame in steady state: after a first frame has sized every buffer,
// updating the render scene from the world and rendering the wrist camera's colour + depth with
// the D435 noise, or a study-camera keyframe, allocates nothing in this program's code (a counting
// global operator new, on the thread that renders: what Mesa's and OpenCV's worker threads
// allocate now and then is theirs; measured once: 3 allocations in 20 frames on another thread).
#include "ersa_source_dir.hpp"
#include <gtest/gtest.h>

#include <memory>

#include "../support/counting_new.hpp"
#include "cell/cameras.hpp"
#include "cell/world_scene.hpp"
#include "render/renderer.hpp"
#include "task/scenario_yaml.hpp"
#include "world/world.hpp"

using namespace ersa;

namespace {

struct Cell {
  std::unique_ptr<world::World> world;
  std::shared_ptr<render::Renderer> renderer;
  std::unique_ptr<cell::WorldScene> scene;
  std::vector<cell::CellCamera> cameras;
};

Cell make_cell() {
  auto sc = task::load_scenario_file(std::string(ERSA_SOURCE_DIR) + "/scenarios/dip_or_place.yaml");
  if (!sc) throw std::runtime_error(sc.error().message);
  task::Scenario s = *sc;
  s.arrivals.sequence.clear();
  auto wr = world::World::create(s);
  if (!wr) throw std::runtime_error(wr.error().message);
  Cell c;
  c.world = std::move(*wr);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.48, 0.03, 0.0305);
  c.world->spawn_object("dip", X);
  X.translation() = Eigen::Vector3d(0.53, 0.08, 0.0205);
  c.world->spawn_object("place", X);
  c.world->step_for(0.2);
  c.renderer = std::make_shared<render::Renderer>(render::RendererConfig{});
  c.scene = std::make_unique<cell::WorldScene>(*c.world);
  c.cameras = cell::cell_cameras(c.world->cell(), c.world->robot_model());
  return c;
}

}  // namespace

TEST(FrameAllocation, CounterSeesAllocations) {
  // Explicit calls: a new-expression's allocation may be elided by the optimiser.
  const long before = ersa::test::allocation_count_this_thread();
  void* p = ::operator new(64);
  ::operator delete(p);
  void* q = ::operator new(64, std::align_val_t(64));
  ::operator delete(q, std::align_val_t(64));
  EXPECT_EQ(ersa::test::allocation_count_this_thread() - before, 2);
}

TEST(FrameAllocation, NoneInTwentySteadyWristFramesWithDepthNoise) {
  Cell c = make_cell();
  const cell::CellCamera& wrist = *cell::find_camera(c.cameras, "wrist");
  cell::CameraFrame frame;
  std::uint64_t seed = 1;
  c.scene->update(*c.world);
  cell::render_camera(*c.renderer, *c.scene, wrist, true, seed++, frame);  // sizes the buffers
  long allocations = 0;
  for (int i = 0; i < 20; ++i) {
    c.world->step();  // the step's own allocations are WorldAllocation's
    const long before = ersa::test::allocation_count_this_thread();
    c.scene->update(*c.world);
    cell::render_camera(*c.renderer, *c.scene, wrist, true, seed++, frame);
    allocations += ersa::test::allocation_count_this_thread() - before;
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_FALSE(frame.colour.empty());
  EXPECT_FALSE(frame.depth.empty());
}

TEST(FrameAllocation, NoneInTwentySteadyStudyKeyframes) {
  Cell c = make_cell();
  const cell::CellCamera& study = *cell::find_camera(c.cameras, "study");
  cell::CameraFrame frame;
  c.scene->update(*c.world);
  cell::render_camera(*c.renderer, *c.scene, study, false, 1, frame);
  long allocations = 0;
  for (int i = 0; i < 20; ++i) {
    c.world->step();
    const long before = ersa::test::allocation_count_this_thread();
    c.scene->update(*c.world);
    cell::render_camera(*c.renderer, *c.scene, study, false, 1, frame);
    allocations += ersa::test::allocation_count_this_thread() - before;
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_FALSE(frame.colour.empty());
}
