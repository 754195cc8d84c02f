// The study cell's frames as a session makes them (wall time and the process's CPU time per
// frame; llvmpipe rasterizes in a thread of its own): the wrist D435 frame, 640x480 colour + depth with
// the noise model (CellPerception's frame), its colour alone, a study-camera keyframe (colour
// only, 1024x768), the scene update, and one whole perceive() (frame + detection) with two objects
// in the arrival rectangle seen from the observation pose. Run with LP_NUM_THREADS=1 (CPU time is
// the process's, llvmpipe's thread included).
#include "ersa_source_dir.hpp"
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>

#include "cell/cameras.hpp"
#include "cell/cell_perception.hpp"
#include "cell/world_scene.hpp"
#include "render/renderer.hpp"
#include "world/controllers/motion.hpp"
#include "task/scenario_yaml.hpp"
#include "world/world.hpp"

using namespace ersa;
using Clock = std::chrono::steady_clock;

namespace {

double process_cpu() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

// Mean over n frames, and the fastest of five rounds of n/5 frames: on a shared machine the
// slowest rounds are other people's load, the fastest the closest to an idle core.
template <class F>
void time_it(const char* what, int n, F&& f) {
  f();  // warm-up: uploads, first-use costs
  const int rounds = n >= 5 ? 5 : 1, per = n / rounds;
  double wall = 0, cpu = 0, best_wall = 1e9, best_cpu = 1e9;
  for (int r = 0; r < rounds; ++r) {
    const double c0 = process_cpu();
    const auto t0 = Clock::now();
    for (int i = 0; i < per; ++i) f();
    const double w = std::chrono::duration<double>(Clock::now() - t0).count(), c = process_cpu() - c0;
    wall += w, cpu += c;
    best_wall = std::min(best_wall, w / per), best_cpu = std::min(best_cpu, c / per);
  }
  const int frames = rounds * per;
  std::printf("%-44s %7.3f ms wall, %7.3f ms CPU; fastest round %7.3f wall, %7.3f CPU (%d frames)\n", what,
              1e3 * wall / frames, 1e3 * cpu / frames, 1e3 * best_wall, 1e3 * best_cpu, frames);
}

}  // namespace

int main(int argc, char** argv) {
  // usage: cell_frame_bench [FRAMES] [cull]
  char* end = nullptr;
  const long n_arg = argc > 1 ? std::strtol(argv[1], &end, 10) : 30;
  if (argc > 3 || (argc > 1 && (*end != '\0' || n_arg < 1 || n_arg > 100000)) ||
      (argc > 2 && std::string(argv[2]) != "cull")) {
    std::fprintf(stderr, "usage: cell_frame_bench [FRAMES (1-100000, default 30)] [cull]\n");
    return 2;
  }
  const int n = int(n_arg);
  auto sc = task::load_scenario_file(std::string(ERSA_SOURCE_DIR) + "/scenarios/dip_or_place.yaml");
  if (!sc) {
    std::fprintf(stderr, "%s\n", sc.error().message.c_str());
    return 2;
  }
  task::Scenario s = *sc;
  s.arrivals.sequence.clear();
  s.fixture("crosses").occupied = {0};
  auto wr = world::World::create(s);
  if (!wr) {
    std::fprintf(stderr, "%s\n", wr.error().message.c_str());
    return 2;
  }
  world::World& w = **wr;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.48, 0.03, 0.0305);
  w.spawn_object("dip", X);
  X.translation() = Eigen::Vector3d(0.53, 0.08, 0.0205);
  w.spawn_object("place", X);
  // The observation pose: TCP at (0.50, 0.05, 0.50), gripper down.
  Eigen::Isometry3d obs = Eigen::Isometry3d::Identity();
  obs.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  obs.translation() = Eigen::Vector3d(0.50, 0.05, 0.50);
  if (world::move_to(w, obs).status != world::MoveStatus::Reached) std::fprintf(stderr, "observation pose not reached\n");
  w.step_for(0.3);

  // Second argument "cull": RendererConfig::cull_closed_back_faces on (off by default).
  render::RendererConfig rc;
  rc.cull_closed_back_faces = argc > 2 && std::string(argv[2]) == "cull";
  auto renderer = std::make_shared<render::Renderer>(rc);
  cell::WorldScene scene(w);
  const auto cams = cell::cell_cameras(w.cell(), w.robot_model());
  const cell::CellCamera& wrist = *cell::find_camera(cams, "wrist");
  const cell::CellCamera& study = *cell::find_camera(cams, "study");
  cell::CameraFrame frame, key;
  std::printf("scene: %zu drawables, %zu triangles; %s; back-face culling %s\n", scene.scene().drawables.size(),
              scene.scene().triangle_count(), renderer->context().renderer_string().c_str(), rc.cull_closed_back_faces ? "on" : "off");
  std::uint64_t seed = 1;
  time_it("scene update", n * 10, [&] { scene.update(w); });
  time_it("wrist 640x480 colour + depth + D435 noise", n, [&] { cell::render_camera(*renderer, scene, wrist, true, seed++, frame); });
  time_it("wrist 640x480 colour only", n, [&] { cell::render_camera(*renderer, scene, wrist, false, seed, frame); });
  time_it("study keyframe 1024x768 colour", n, [&] { cell::render_camera(*renderer, scene, study, false, seed, key); });
  // The wrist frame's parts: the colour pass, the depth pass (draw, read-back, linearisation),
  // the D435 noise on the depth image, and the detector on the frame.
  {
    cell::render_camera(*renderer, scene, wrist, true, seed, frame);
    const Eigen::Isometry3d X = frame.X_world_camera;
    cv::Mat c, d, noisy;
    time_it("  part: wrist colour pass 640x480", n, [&] { renderer->render_colour(scene.scene(), wrist.K, X, c); });
    time_it("  part: wrist depth pass 640x480", n, [&] { renderer->render_depth(scene.scene(), wrist.K_depth, X, d); });
    time_it("  part: D435 noise 640x480", n, [&] { render::apply_d435_depth_model(d, wrist.K_depth.fx, seed++, wrist.depth_model, noisy); });
    const auto f = cell::rgbd_frame(frame);
    const auto db = cell::object_database(w.cell());
    perception::DetectorConfig dc;
    dc.depth_min_range = wrist.depth_model.min_range_m;
    std::size_t nd = 0;
    time_it("  part: detection on the wrist frame", n, [&] { nd = perception::detect_objects(f, db, dc).detections.size(); });
    std::printf("  detections: %zu\n", nd);
  }
  cell::CellPerception perception(w, {}, renderer);
  std::size_t found = 0;
  time_it("perceive(): wrist frame + detection", n, [&] { found = perception.perceive().detections.size(); });
  std::printf("detections per perceive: %zu\n", found);
  return 0;
}
