// session_bench [--profiles expert,typical,novice] [--seeds N] [--first S] [--fast] [--speed]
//               [--reference] [--compare] [--set physics.KEY=VALUE ...]
// Whole teach sessions (the shipped scenario, plan and profiles, no keyframes) in one process:
// per profile the simulated/wall and simulated/CPU ratios.
// --reference the reference stepping (bench/physics_set.hpp) instead of the shipped settings
// --fast      the quiet-time settings of docs/performance.md (object_sleeping, skip_quiet)
// --speed     the speed settings of bench/physics_set.hpp (quiet time and solver effort)
// --set       any physics setting (object_sleeping, skip_quiet, solver_iterations, quiet_time, ...)
// --compare   each seed also with the reference stepping (set explicitly), and a line
//             saying whether structure, commands, hints, gestures and the final run are the same.
#include "ersa_source_dir.hpp"
#include "physics_set.hpp"
#include <array>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "ersa/program_json.hpp"
#include "ersa/session_log.hpp"
#include "ersa/stage_clock.hpp"
#include "operator/session_audit.hpp"
#include "operator/virtual_operator.hpp"
#include "robot/robot_model.hpp"
#include "task/scenario_yaml.hpp"

namespace {

double cpu_now() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}


struct Run {
  bool ok = false;
  ersa::op::TeachResult r;
  ersa::op::GestureAudit a;
  double cpu = 0;
  std::array<double, std::size_t(ersa::stage::Stage::Count)> stages{};
};

}  // namespace

int main(int argc, char** argv) {
  int seeds = 1, first = 1;
  bool compare = false;
  std::vector<std::string> profiles{"expert", "typical", "novice"};
  const std::string root = ERSA_SOURCE_DIR;
  auto loaded = task::load_scenario_file(root + "/scenarios/dip_or_place.yaml");
  if (!loaded) {
    std::fprintf(stderr, "session_bench: %s\n", loaded.error().message.c_str());
    return 2;
  }
  // "fast" is the shipped scenario (plus the options below); the comparison is always with the
  // reference stepping, set explicitly.
  task::Scenario reference_scenario = *loaded;
  reference_settings(reference_scenario.physics);
  const task::Scenario reference = reference_scenario;
  task::Scenario fast = *loaded;
  for (int i = 1; i < argc; ++i) {
    const bool has = i + 1 < argc;
    if (!std::strcmp(argv[i], "--seeds") && has) seeds = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--first") && has) first = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--compare")) compare = true;
    else if (!std::strcmp(argv[i], "--reference")) reference_settings(fast.physics);
    else if (!std::strcmp(argv[i], "--fast")) {
      fast.physics.object_sleeping = true;
      fast.physics.skip_quiet = true;
    } else if (!std::strcmp(argv[i], "--speed")) {
      speed_settings(fast.physics);
    } else if (!std::strcmp(argv[i], "--set") && has) {
      if (!set_physics(fast.physics, argv[++i])) {
        std::fprintf(stderr, "session_bench: unknown setting '%s'\n", argv[i]);
        return 2;
      }
    } else if (!std::strcmp(argv[i], "--profiles") && has) {
      profiles.clear();
      std::stringstream ss(argv[++i]);
      for (std::string p; std::getline(ss, p, ',');) profiles.push_back(p);
    } else {
      std::fprintf(stderr, "usage: session_bench [--profiles a,b] [--seeds N] [--first S] [--fast] [--speed] [--reference] [--compare] [--set KEY=VALUE]\n");
      return 2;
    }
  }
  auto plan = ersa::op::load_plan_file(root + "/scenarios/dip_or_place.plan.yaml");
  auto ref_program = ersa::load_program_file(root + "/scenarios/programs/dip_or_place.json");
  if (!plan || !ref_program) {
    std::fprintf(stderr, "session_bench: cannot load the plan or the reference program\n");
    return 2;
  }
  const auto model = ersa::robot::RobotModel::load(ersa::robot::default_robot_urdf_path());
  const auto tol = ersa::op::reference_comparison_tolerance();
  const auto& fp = fast.physics;
  std::printf("settings: %s (quiet_time %.3g s, joint %.3g, object %.3g)\n", describe_speed(fp).c_str(), fp.quiet_time,
              fp.quiet_joint_speed, fp.quiet_object_speed);
  const std::string dir = (std::filesystem::temp_directory_path() / "session_bench").string();

  auto& sclock = ersa::stage::clock();
  constexpr std::size_t kStages = std::size_t(ersa::stage::Stage::Count);
  auto run = [&](const task::Scenario& sc, const ersa::op::Profile& prof, int seed, const std::string& tag) {
    Run out;
    ersa::op::TeachOptions opt;
    opt.seed = std::uint64_t(seed);
    opt.keyframes = false;
    opt.out_dir = dir + "/" + prof.name + "_" + tag + "_seed" + std::to_string(seed);
    std::filesystem::remove_all(opt.out_dir);
    const auto before = sclock.seconds;
    sclock.enabled = true;
    const double c0 = cpu_now();
    auto r = ersa::op::teach(sc, *plan, prof, opt);
    out.cpu = cpu_now() - c0;
    sclock.enabled = false;
    for (std::size_t k = 0; k < kStages; ++k) out.stages[k] = sclock.seconds[k] - before[k];
    if (!r) {
      std::printf("  seed %d %s: FAILED %s\n", seed, tag.c_str(), r.error().message.c_str());
      return out;
    }
    out.ok = true;
    out.r = std::move(*r);
    if (auto log = ersa::session::read_session_file(opt.out_dir + "/session.jsonl"))
      out.a = ersa::op::audit_gestures(*log, model, ersa::op::X_world_base(sc));
    return out;
  };

  auto print_stages = [&](const char* what, const std::array<double, kStages>& sec, double wall_total, double sim_total) {
    double sum = 0;
    std::printf("  %s per-stage wall time (share of wall; wall s per simulated s):", what);
    for (std::size_t k = 0; k < kStages; ++k) {
      sum += sec[k];
      std::printf(" %s %.1f %% (%.4f);", ersa::stage::name(ersa::stage::Stage(k)), 100.0 * sec[k] / wall_total, sec[k] / sim_total);
    }
    std::printf(" other %.1f %%\n", 100.0 * (wall_total - sum) / wall_total);
  };
  int all_same = 0, compared = 0;
  for (const auto& name : profiles) {
    auto profile = ersa::op::load_profile_file(ersa::op::profile_path(name));
    if (!profile) {
      std::fprintf(stderr, "session_bench: %s\n", profile.error().message.c_str());
      return 2;
    }
    double sim = 0, wall = 0, cpu = 0, sim_ref = 0, wall_ref = 0, cpu_ref = 0;
    std::array<double, kStages> st{}, st_ref{};
    int n = 0, n_ref = 0, matches = 0;
    for (int s = first; s < first + seeds; ++s) {
      Run f = run(fast, *profile, s, "fast");
      if (!f.ok) continue;
      ++n;
      sim += f.r.stats.teach_time_s;
      wall += f.r.wall_time_s;
      cpu += f.cpu;
      for (std::size_t k = 0; k < kStages; ++k) st[k] += f.stages[k];
      const bool ref_ok = ersa::op::compare_programs(f.r.program, *ref_program, tol).ok() && f.r.stats.hints == 0;
      matches += ref_ok;
      std::printf("%-8s seed %2d: %6.1f s simulated, %5.2f s wall (%.1fx), %5.2f s CPU (%.1fx), states %zu, commands %d, hints %d, gestures %d/%d, false %d, run %s, reference %s\n",
                  name.c_str(), s, f.r.stats.teach_time_s, f.r.wall_time_s, f.r.stats.teach_time_s / f.r.wall_time_s, f.cpu,
                  f.r.stats.teach_time_s / f.cpu, f.r.program.states().size(), f.r.stats.commands_applied, f.r.stats.hints,
                  f.a.recognized, f.a.intended, f.a.false_gestures, f.r.stats.final_run_end.c_str(), ref_ok ? "yes" : "no");
      std::fflush(stdout);
      if (!compare) continue;
      Run g = run(reference, *profile, s, "ref");
      if (!g.ok) continue;
      ++n_ref;
      sim_ref += g.r.stats.teach_time_s;
      wall_ref += g.r.wall_time_s;
      cpu_ref += g.cpu;
      for (std::size_t k = 0; k < kStages; ++k) st_ref[k] += g.stages[k];
      // Two taught programs of one seed: the same structure, poses within the reference tolerance.
      const auto cmp = ersa::op::compare_programs(f.r.program, g.r.program, ersa::op::CompareTolerance{});
      const bool same_structure = cmp.same_structure && cmp.max_position_error_m <= tol.position_m &&
                                  cmp.max_angle_error_rad <= tol.angle_rad;
      const bool same = same_structure && f.r.stats.commands_applied == g.r.stats.commands_applied &&
                        f.r.stats.hints == g.r.stats.hints && f.r.stats.undos == g.r.stats.undos &&
                        f.r.stats.errors == g.r.stats.errors && f.r.stats.final_run_end == g.r.stats.final_run_end &&
                        f.a.recognized == g.a.recognized && f.a.intended == g.a.intended &&
                        f.a.false_gestures == g.a.false_gestures;
      ++compared;
      all_same += same;
      std::printf("%-8s seed %2d ref: %6.1f s simulated, %5.2f s wall (%.1fx), %5.2f s CPU (%.1fx), commands %d, hints %d, gestures %d/%d, false %d, run %s; same as fast: %s%s (poses differ by up to %.2f mm, %.4f rad)\n",
                  name.c_str(), s, g.r.stats.teach_time_s, g.r.wall_time_s, g.r.stats.teach_time_s / g.r.wall_time_s, g.cpu,
                  g.r.stats.teach_time_s / g.cpu, g.r.stats.commands_applied, g.r.stats.hints, g.a.recognized, g.a.intended,
                  g.a.false_gestures, g.r.stats.final_run_end.c_str(), same ? "yes" : "NO", same_structure ? "" : " (structure differs)", 1e3 * cmp.max_position_error_m, cmp.max_angle_error_rad);
      std::fflush(stdout);
    }
    std::printf("%s: %d sessions, reference structure without hints %d/%d: simulated/wall %.1fx, simulated/CPU %.1fx (%.1f s simulated per session)\n",
                name.c_str(), n, matches, n, wall > 0 ? sim / wall : 0.0, cpu > 0 ? sim / cpu : 0.0, n ? sim / n : 0.0);
    if (n) print_stages("fast", st, wall, sim);
    if (n_ref) print_stages("reference", st_ref, wall_ref, sim_ref);
    if (n_ref)
      std::printf("%s reference stepping: %d sessions: simulated/wall %.1fx, simulated/CPU %.1fx; CPU ratio reference/fast %.2f\n",
                  name.c_str(), n_ref, sim_ref / wall_ref, sim_ref / cpu_ref, cpu_ref / cpu);
    std::fflush(stdout);
  }
  if (compared) std::printf("same outcome as the reference stepping: %d/%d sessions\n", all_same, compared);
  return 0;
}
