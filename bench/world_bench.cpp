// World benchmark: (1) simulated seconds per wall second of the full cell (arm moving, objects
// resting, controllers, contacts, arrivals); (2) the cost of one cell step relative to one bare
// btMultiBodyDynamicsWorld::stepSimulation of the same bodies, measured in one run, interleaved;
// for the reference settings and the quiet-time settings, with the arm moving and holding still.
#include "ersa_source_dir.hpp"
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "world/scenario_yaml.hpp"
#include "world/world.hpp"

using namespace world;
using Clock = std::chrono::steady_clock;

namespace {

// (1) and (2) for one set of physics settings; `moving` false: the arm holds still (quiet time).
void bench(Scenario s, const char* label, bool moving) {
  s.arrivals.sequence.clear();
  s.crosses.occupied = {0, 1, 2};
  auto wr = World::create(s);
  if (!wr) { std::fprintf(stderr, "%s\n", wr.error().message.c_str()); std::exit(2); }
  World& w = **wr;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.50, 0.05, 0.0305);
  w.spawn_object("dip", X);
  X.translation() = Eigen::Vector3d(0.40, 0.25, 0.0205);
  w.spawn_object("place", X);
  w.step_for(moving ? 0.5 : 3.0);  // at rest: past Bullet's 2 s deactivation time
  const Vector7d qa = w.q();
  Vector7d qb = qa;
  qb[0] += 0.6;
  qb[1] -= 0.2;
  qb[3] += 0.3;
  const Vector7d v = 0.5 * w.robot_model().velocity_limits();
  bool towards_b = true;
  auto keep_moving = [&] {
    if (moving && w.arm().trajectory_done(w.time())) {
      w.arm().follow(JointTrajectory::plan(w.q(), towards_b ? qb : qa, v, w.arm().config().a_max, w.time()));
      towards_b = !towards_b;
    }
  };
  // (1) throughput of the full cell
  const int n = 20000;
  const std::int64_t skipped0 = w.skipped_step_count();
  auto t0 = Clock::now();
  for (int i = 0; i < n; ++i) {
    keep_moving();
    w.step();
  }
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  std::printf("%s, %s: %d steps of %.4f s in %.3f s wall: %.1f simulated s per wall s, %.1f us/step, %lld skipped\n", label,
              moving ? "arm moving" : "arm holding still", n, w.dt(), wall, n * w.dt() / wall, 1e6 * wall / n,
              (long long)(w.skipped_step_count() - skipped0));
  // (2) interleaved blocks: cell step vs bare stepSimulation on the same bodies (same settings:
  // the same btMultiBodyDynamicsWorld, its sleeping objects included)
  double t_cell = 0, t_bare = 0;
  const int blocks = 200, per = 50;  // short blocks: the bare world gets gravity torques only
  for (int b = 0; b < blocks; ++b) {
    auto a = Clock::now();
    for (int i = 0; i < per; ++i) {
      keep_moving();
      w.step();
    }
    auto m = Clock::now();
    const Vector7d g = w.dynamics().g();
    for (int i = 0; i < per; ++i) {
      for (int k = 0; k < 7; ++k) w.multibody().addJointTorque(k, g[k]);  // bodies 0-6 are the arm joints here
      w.bullet().stepSimulation(w.dt(), 0, w.dt());
    }
    auto e = Clock::now();
    t_cell += std::chrono::duration<double>(m - a).count();
    t_bare += std::chrono::duration<double>(e - m).count();
  }
  std::printf("%s, %s: cell step %.1f us, bare btMultiBodyDynamicsWorld step %.1f us, ratio %.3f (goal <= 1.2)\n", label,
              moving ? "arm moving" : "arm holding still", 1e6 * t_cell / (blocks * per), 1e6 * t_bare / (blocks * per),
              t_cell / t_bare);
  std::fflush(stdout);
}

}  // namespace

int main() {
  auto sc = load_scenario_file(std::string(ERSA_SOURCE_DIR) + "/scenarios/dip_or_place.yaml");
  if (!sc) { std::fprintf(stderr, "%s\n", sc.error().message.c_str()); return 2; }
  const Scenario ref = *sc;
  Scenario sleeping = ref;
  sleeping.physics.object_sleeping = true;
  Scenario quiet = sleeping;
  quiet.physics.skip_quiet = true;
  bench(ref, "reference", true);
  bench(sleeping, "object_sleeping", true);
  bench(quiet, "object_sleeping + skip_quiet", true);
  bench(ref, "reference", false);
  bench(sleeping, "object_sleeping", false);
  bench(quiet, "object_sleeping + skip_quiet", false);
  return 0;
}
