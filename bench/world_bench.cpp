// World benchmark: (1) simulated seconds per wall second of the full cell (arm moving, objects
// resting, controllers, contacts, arrivals); (2) the cost of one cell step relative to one bare
// btMultiBodyDynamicsWorld::stepSimulation of the same bodies, measured in one run, interleaved;
// for the reference settings, the quiet-time settings and the solver-effort settings,
// with the arm moving and holding still. Every time is CPU time of the benchmark's thread
// (CLOCK_THREAD_CPUTIME_ID), so a loaded machine inflates it less than wall time.
// world_bench [--set physics.KEY=VALUE ...]: the settings of the last rows (default: the speed
// settings of physics_set.hpp).
#include "ersa_source_dir.hpp"
#include "physics_set.hpp"
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>

#include "task/scenario_yaml.hpp"
#include "world/world.hpp"

using namespace world;
using task::Scenario;
using task::load_scenario_file;

namespace {

double cpu_now() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

// (1) and (2) for one set of physics settings; `moving` false: the arm holds still (quiet time).
void bench(Scenario s, const char* label, bool moving) {
  s.arrivals.sequence.clear();
  s.fixture("crosses").occupied = {0, 1, 2};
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
  const double t0 = cpu_now();
  for (int i = 0; i < n; ++i) {
    keep_moving();
    w.step();
  }
  const double wall = cpu_now() - t0;
  std::printf("%s, %s: %d steps of %.4f s in %.3f s CPU: %.1f simulated s per CPU s, %.1f us CPU/step, %lld skipped\n", label,
              moving ? "arm moving" : "arm holding still", n, w.dt(), wall, n * w.dt() / wall, 1e6 * wall / n,
              (long long)(w.skipped_step_count() - skipped0));
  // (2) interleaved blocks: cell step vs bare stepSimulation on the same bodies (same settings:
  // the same btMultiBodyDynamicsWorld, its sleeping objects included)
  double t_cell = 0, t_bare = 0;
  const int blocks = 200, per = 50;  // short blocks: the bare world gets gravity torques only
  for (int b = 0; b < blocks; ++b) {
    const double a = cpu_now();
    for (int i = 0; i < per; ++i) {
      keep_moving();
      w.step();
    }
    const double m = cpu_now();
    Vector7d g;
    w.dynamics().inverse_dynamics(w.q(), Vector7d::Zero(), g);
    for (int i = 0; i < per; ++i) {
      for (int k = 0; k < 7; ++k) w.multibody().addJointTorque(k, g[k]);  // bodies 0-6 are the arm joints here
      w.bullet().stepSimulation(w.dt(), 0, w.dt());
    }
    const double e = cpu_now();
    t_cell += m - a;
    t_bare += e - m;
  }
  std::printf("%s, %s: cell step %.1f us CPU, bare btMultiBodyDynamicsWorld step %.1f us CPU, ratio %.3f (goal <= 1.2)\n", label,
              moving ? "arm moving" : "arm holding still", 1e6 * t_cell / (blocks * per), 1e6 * t_bare / (blocks * per),
              t_cell / t_bare);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  auto sc = load_scenario_file(std::string(ERSA_SOURCE_DIR) + "/scenarios/dip_or_place.yaml");
  if (!sc) { std::fprintf(stderr, "%s\n", sc.error().message.c_str()); return 2; }
  Scenario ref = *sc;
  reference_settings(ref.physics);  // whatever the shipped scenario says
  Scenario speed = ref;
  speed_settings(speed.physics);
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--set") && i + 1 < argc && set_physics(speed.physics, argv[i + 1])) ++i;
    else {
      std::fprintf(stderr, "usage: world_bench [--set physics.KEY=VALUE ...]\n");
      return 2;
    }
  }
  const std::string speed_label = "speed settings (" + describe_speed(speed.physics) + ")";
  Scenario sleeping = ref;
  sleeping.physics.object_sleeping = true;
  Scenario quiet = sleeping;
  quiet.physics.skip_quiet = true;
  bench(ref, "reference", true);
  bench(sleeping, "object_sleeping", true);
  bench(quiet, "object_sleeping + skip_quiet", true);
  bench(speed, speed_label.c_str(), true);
  bench(ref, "reference", false);
  bench(sleeping, "object_sleeping", false);
  bench(quiet, "object_sleeping + skip_quiet", false);
  bench(speed, speed_label.c_str(), false);
  return 0;
}
