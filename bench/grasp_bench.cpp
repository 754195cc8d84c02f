// grasp_bench [--grasps N] [--seed S] [--speed] [--reference] [--set KEY=VALUE ...]: seeded grasps of both classes at
// varied poses in the arrival rectangle (position, yaw, a rest of 0.3-3 s before the gripper
// comes, so sleeping objects are grasped too). Each: open, above, down at 0.2 m/s, close, lift
// at 0.3 m/s, one 10 cm dip at 0.5 m/s, carry 15 cm sideways. Held = held_object() at the end
// and the object's slip relative to the TCP since the lift <= 3 mm. Prints the rate per class,
// the worst slip and CPU time per grasp. Settings as in session_bench (physics.* keys; --speed the
// speed settings of physics_set.hpp, --reference the reference stepping, before any --set; without
// either, the shipped scenario's settings).
#include "ersa_source_dir.hpp"
#include "physics_set.hpp"
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <random>
#include <string>

#include "world/controllers/motion.hpp"
#include "task/scenario_yaml.hpp"
#include "world/world.hpp"

using namespace world;
using task::Scenario;
using task::load_scenario_file;

namespace {

double cpu_now() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}


Eigen::Isometry3d down(const Eigen::Vector3d& p, double yaw) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX())).toRotationMatrix();
  X.translation() = p;
  return X;
}

bool go(World& w, const Eigen::Isometry3d& X, double speed = 0.0) {
  MoveOptions o;
  o.max_tcp_speed = speed;
  return move_to(w, X, o).status == MoveStatus::Reached;
}

}  // namespace

int main(int argc, char** argv) {
  int grasps = 100;
  std::uint64_t seed = 1;
  auto sc = load_scenario_file(std::string(ERSA_SOURCE_DIR) + "/scenarios/dip_or_place.yaml");
  if (!sc) {
    std::fprintf(stderr, "%s\n", sc.error().message.c_str());
    return 2;
  }
  Scenario s = *sc;
  for (int i = 1; i < argc; ++i) {
    const bool has = i + 1 < argc;
    if (!std::strcmp(argv[i], "--grasps") && has) grasps = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--seed") && has) seed = std::uint64_t(std::atoll(argv[++i]));
    else if (!std::strcmp(argv[i], "--speed")) speed_settings(s.physics);
    else if (!std::strcmp(argv[i], "--reference")) reference_settings(s.physics);
    else if (!std::strcmp(argv[i], "--set") && has && set_physics(s.physics, argv[i + 1])) ++i;
    else {
      std::fprintf(stderr, "usage: grasp_bench [--grasps N] [--seed S] [--speed] [--reference] [--set physics.KEY=VALUE]\n");
      return 2;
    }
  }
  s.arrivals.sequence.clear();
  s.fixture("crosses").occupied.clear();
  auto wr = World::create(s);
  if (!wr) {
    std::fprintf(stderr, "%s\n", wr.error().message.c_str());
    return 2;
  }
  World& w = **wr;
  const Vector7d q_home = w.q();
  std::mt19937_64 rng(seed);
  auto uni = [&](double a, double b) { return a + (b - a) * (double(rng() >> 11) * 0x1.0p-53); };
  const auto& rect = s.fixture("rectangle");
  const auto& c = s.fixture("container");
  const double dip_depth = s.find_role("dip")->depth;
  const char* classes[2] = {"dip", "place"};
  int held[2] = {0, 0}, tried[2] = {0, 0}, failed_moves[2] = {0, 0};
  double worst_slip[2] = {0, 0};
  const double c0 = cpu_now();
  const std::int64_t skipped0 = w.skipped_step_count(), steps0 = w.step_count();
  for (int g = 0; g < grasps; ++g) {
    const int k = g % 2;
    const ObjectClassConfig* cls = s.find_class(classes[k]);
    const double x = rect.center[0] + uni(-0.35, 0.35) * rect.size[0];
    const double y = rect.center[1] + uni(-0.35, 0.35) * rect.size[1];
    const double yaw = uni(-M_PI, M_PI);
    const double rest = uni(0.3, 3.0);
    w.reset_arm(q_home);
    Eigen::Isometry3d X0 = Eigen::Isometry3d::Identity();
    X0.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    X0.translation() = Eigen::Vector3d(x, y, 0.5 * cls->height() + 0.0005);
    const int id = w.spawn_object(cls->name, X0);
    ++tried[k];
    w.step_for(rest);
    const auto o = w.object(id);
    const Eigen::Vector3d p = o->X_world_object.translation();
    const double oy = std::atan2(o->X_world_object.linear()(1, 0), o->X_world_object.linear()(0, 0));
    const double gy = cls->symmetry.continuous ? 0.0 : std::remainder(oy, cls->symmetry.period);
    const double h = std::max(0.5 * cls->height(), 0.025);
    bool ok = actuate_gripper(w, false, 1.5) && go(w, down({p.x(), p.y(), 0.20}, gy)) &&
              go(w, down({p.x(), p.y(), h}, gy), 0.2) && actuate_gripper(w, true, 2.0) &&
              go(w, down({p.x(), p.y(), 0.20}, gy), 0.3);
    double slip = 0;
    if (ok && w.held_object() == id) {
      const Eigen::Vector3d rel0 = w.X_world_tcp().inverse() * w.object(id)->X_world_object.translation();
      auto track = [&] {
        const Eigen::Vector3d rel = w.X_world_tcp().inverse() * w.object(id)->X_world_object.translation();
        slip = std::max(slip, (rel - rel0).norm());
      };
      const double top = c.rim_height - dip_depth - 0.01 + (0.20 - (p.z() - 0.5 * cls->height())) + 0.10;
      ok = go(w, down({c.center[0], c.center[1], top}, gy));
      track();
      ok = ok && go(w, down({c.center[0], c.center[1], top - 0.10}, gy), 0.5);
      track();
      ok = ok && go(w, down({c.center[0], c.center[1], top}, gy), 0.5);
      track();
      ok = ok && go(w, down({c.center[0] + 0.15, c.center[1] - 0.15, top}, gy));
      track();
    } else {
      ok = false;
    }
    if (!ok && w.held_object() != id) {
      // count below as not held
    }
    const bool good = ok && w.held_object() == id && slip <= 3e-3;
    held[k] += good;
    if (!ok) ++failed_moves[k];
    worst_slip[k] = std::max(worst_slip[k], slip);
    w.set_gripper(ersa::ToolState::Open);
    w.remove_object(id);
    w.step_for(0.05);
  }
  const double cpu = cpu_now() - c0;
  std::printf("settings: %s\n", describe_speed(s.physics).c_str());
  for (int k = 0; k < 2; ++k)
    std::printf("%-5s: %d/%d held without slip > 3 mm (%.2f %%), %d not completed, worst slip %.3f mm\n", classes[k], held[k],
                tried[k], tried[k] ? 100.0 * held[k] / tried[k] : 0.0, failed_moves[k], 1e3 * worst_slip[k]);
  std::printf("both : %d/%d (%.2f %%); %.3f s CPU per grasp; %lld of %lld steps skipped\n", held[0] + held[1], tried[0] + tried[1],
              100.0 * (held[0] + held[1]) / std::max(1, tried[0] + tried[1]), cpu / std::max(1, grasps),
              (long long)(w.skipped_step_count() - skipped0), (long long)(w.step_count() - steps0));
  return 0;
}
