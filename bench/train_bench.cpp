// train_bench [--seconds S]: the training server's per-step work without the network, on the
// shipped scenario, while a hand drags the gripper in a circle (the busiest guiding case):
// - step loop margin over real time: simulated seconds per wall second of the loop as the
//   server runs it (physics + hand + joint-state sample + recognizer/programmer + state messages
//   at 50 Hz + the wrist image at 2 Hz); the server needs >= 1 to keep up, the target is >= 2;
// - state messages per second the session can build (each with every drawable's pose), and their size.
// The input-to-motion latency is measured in the browser test (tests/train/browser_test.mjs,
// WORK/browser_figures.json). Figures: docs/performance.md, "Training server".
#include "ersa_source_dir.hpp"
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "train/train_session.hpp"
#include "task/scenario_yaml.hpp"
#include "world/world.hpp"

int main(int argc, char** argv) {
  double seconds = 10.0;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--seconds") && i + 1 < argc) seconds = std::atof(argv[++i]);
    else return std::fprintf(stderr, "usage: train_bench [--seconds S]\n"), 2;
  }
  auto scenario = task::load_scenario_file(std::string(ERSA_SOURCE_DIR) + "/scenarios/dip_or_place.yaml");
  if (!scenario) return std::fprintf(stderr, "train_bench: %s\n", scenario.error().message.c_str()), 2;
  using clock = std::chrono::steady_clock;
  // CPU time of the process (llvmpipe renders on its own threads) too: on a shared machine the wall time says how loaded it was, the
  // CPU time what the loop needs from one core.
  auto cpu = [] {
    timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
  };
  ersa::train::TrainConfig cfg;
  cfg.diagram_svg = false;
  ersa::train::TrainSession s(*scenario, cfg);
  const int client = s.connect();
  s.take_outbox();
  std::int64_t seq = 0;
  auto msg = [&](const std::string& body) { s.receive(client, "{\"seq\":" + std::to_string(++seq) + "," + body + "}"); };
  const Eigen::Vector3d p = s.world().X_world_tcp().translation() + Eigen::Vector3d(0, 0, 0.06);
  char buf[256];
  std::snprintf(buf, sizeof buf, "\"type\":\"grab\",\"point\":[%g,%g,%g]", p.x(), p.y(), p.z());
  msg(buf);
  std::size_t bytes = 0, state_msgs = 0, wrist = 0;
  const auto t0 = clock::now();
  const double c0 = cpu();
  const int steps = static_cast<int>(seconds / s.dt());
  for (int k = 0; k < steps; ++k) {
    if (k % 16 == 0) {  // a mouse event every 16 ms: a 6 cm circle every 3 s
      const double a = 2 * M_PI * s.time() / 3.0;
      std::snprintf(buf, sizeof buf, "\"type\":\"drag\",\"offset\":[%g,%g,0],\"twist\":0", 0.06 * std::cos(a) - 0.06,
                    0.06 * std::sin(a));
      msg(buf);
    }
    s.step();
    s.publish_due(false);
    for (auto& o : s.take_outbox()) {
      if (o.binary) ++wrist;
      else if (o.data.rfind("{\"d\"", 0) == 0 || o.data.find("\"type\":\"state\"") != std::string::npos) ++state_msgs, bytes += o.data.size();
    }
  }
  const double wall = std::chrono::duration<double>(clock::now() - t0).count();
  const double busy = cpu() - c0;
  std::printf("step loop: %.1f s simulated in %.2f s wall (%.2f s CPU): margin over real time %.1fx wall, %.1fx CPU "
              "(%d steps, %.1f us CPU/step)\n",
              s.time(), wall, busy, s.time() / wall, s.time() / busy, steps, 1e6 * busy / steps);
  std::printf("  with %zu state messages (%.0f/s simulated) and %zu wrist images\n", state_msgs, state_msgs / s.time(), wrist);
  // Message building alone.
  const int n = 2000;
  const double c1 = cpu();
  std::size_t size = 0;
  for (int i = 0; i < n; ++i) size += s.state_message(false).size();
  const double w1 = cpu() - c1;
  std::printf("state messages: %.0f/s can be built per CPU second (%.0f us each, %.1f kB each); the page gets %.0f/s\n", n / w1, 1e6 * w1 / n,
              size / double(n) / 1024.0, cfg.state_rate_hz);
  // Response of the arm at rest to one drag (deterministic, simulated time): the server's share
  // of the input-to-motion latency, apart from the network and the browser. The page's first
  // mouse event of a drag moves the hand point by a few mm (the browser test: 3.75 mm steps).
  for (double tau : {0.03, 0.01, 0.0}) {  // a 30 ms low-pass, the shipped one (TrainConfig), none
    for (double step_mm : {1.0, 3.75}) {
      ersa::train::TrainConfig c2 = cfg;
      c2.render_wrist = false;
      c2.target_tau_s = tau;
      ersa::train::TrainSession r(*scenario, c2);
      const int cl = r.connect();
      std::int64_t sq = 0;
      auto m2 = [&](const std::string& body) { r.receive(cl, "{\"seq\":" + std::to_string(++sq) + "," + body + "}"); };
      const Eigen::Vector3d g = r.world().X_world_tcp().translation() + Eigen::Vector3d(0, 0, 0.06);
      std::snprintf(buf, sizeof buf, "\"type\":\"grab\",\"point\":[%g,%g,%g]", g.x(), g.y(), g.z());
      m2(buf);
      for (int k = 0; k < static_cast<int>(1.0 / r.dt()); ++k) r.step();  // a standstill with the hand on
      const Eigen::Vector3d p0 = r.world().X_world_tcp().translation();
      std::snprintf(buf, sizeof buf, "\"type\":\"drag\",\"offset\":[%g,0,0],\"twist\":0", 1e-3 * step_mm);
      m2(buf);
      const double t0s = r.time();
      double t_first = -1, t_02 = -1;
      for (int k = 0; k < static_cast<int>(0.5 / r.dt()) && t_02 < 0; ++k) {
        r.step();
        const double d = (r.world().X_world_tcp().translation() - p0).norm();
        if (t_first < 0 && d > 1e-5) t_first = r.time() - t0s;
        if (d > 2e-4) t_02 = r.time() - t0s;
      }
      auto when = [](double t) { return t < 0 ? std::string("not within 0.5 s") : "after " + std::to_string(std::lround(1e3 * t)) + " ms"; };
      std::printf("response to a %.2f mm drag at rest, target low-pass %.0f ms: TCP moved 0.01 mm %s, 0.2 mm %s (simulated)\n",
                  step_mm, 1e3 * tau, when(t_first).c_str(), when(t_02).c_str());
    }
  }
  return 0;
}
