// operator_bench [--profile NAME] [--seeds N] [--first S]: whole teach sessions of one profile
// (the shipped scenario and plan, no keyframes), one line per seed, then the totals:
// - wall time per session and the ratio of simulated to wall time;
// - sessions that taught the reference structure within tolerance without hints (target: at
//   least 19 of 20 expert seeds);
// - gestures recognized as meant, from the session log's annotations (target: >= 98 % on 20
//   typical sessions) and false gestures;
// - errors by type against their opportunities, with the configured rate and an exact two-sided
//   binomial p-value (target: novice over 50 seeds).
// Seeds S .. S+N-1; split a long run over processes with --first and add the totals.
#include "ersa_source_dir.hpp"
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>

#include "ersa/program_json.hpp"
#include "ersa/session_log.hpp"
#include "operator/session_audit.hpp"
#include "operator/virtual_operator.hpp"
#include "robot/robot_model.hpp"
#include "task/scenario_yaml.hpp"

int main(int argc, char** argv) {
  int seeds = 1, first = 1;
  std::string profile_name = "expert";
  for (int i = 1; i < argc; ++i) {
    const bool has = i + 1 < argc;
    if (!std::strcmp(argv[i], "--seeds") && has) seeds = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--first") && has) first = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--profile") && has) profile_name = argv[++i];
    else {
      std::fprintf(stderr, "usage: operator_bench [--profile NAME] [--seeds N] [--first S]\n");
      return 2;
    }
  }
  const std::string root = ERSA_SOURCE_DIR;
  auto scenario = task::load_scenario_file(root + "/scenarios/dip_or_place.yaml");
  auto plan = ersa::op::load_plan_file(root + "/scenarios/dip_or_place.plan.yaml");
  auto profile = ersa::op::load_profile_file(ersa::op::profile_path(profile_name));
  auto ref = ersa::load_program_file(root + "/scenarios/programs/dip_or_place.json");
  if (!scenario || !plan || !profile || !ref) {
    std::fprintf(stderr, "operator_bench: cannot load the scenario, plan, profile or reference program\n");
    return 2;
  }
  const auto model = ersa::robot::RobotModel::load(ersa::robot::default_robot_urdf_path());
  const auto tol = ersa::op::reference_comparison_tolerance();
  const std::map<std::string, double> rate = {{"forgot_save", profile->errors.forgot_save},
                                              {"wrong_link", profile->errors.wrong_link},
                                              {"forgot_branch", profile->errors.forgot_branch},
                                              {"botched_gesture", profile->errors.botched_gesture}};
  std::map<std::string, int> k, n;
  int matches = 0, finished = 0, hints = 0, intended = 0, recognized = 0, false_gestures = 0, failed = 0;
  double wall = 0, sim = 0;
  const std::string dir = (std::filesystem::temp_directory_path() / ("operator_bench_" + profile_name)).string();
  for (int s = first; s < first + seeds; ++s) {
    ersa::op::TeachOptions opt;
    opt.seed = std::uint64_t(s);
    opt.keyframes = false;
    opt.out_dir = dir + "/seed" + std::to_string(s);
    std::filesystem::remove_all(opt.out_dir);
    auto r = ersa::op::teach(*scenario, *plan, *profile, opt);
    if (!r) {
      std::printf("seed %2d: FAILED %s\n", s, r.error().message.c_str());
      ++failed;
      continue;
    }
    const auto c = ersa::op::compare_programs(r->program, *ref, tol);
    const bool ok = c.ok() && r->stats.hints == 0;
    matches += ok;
    finished += r->stats.finished;
    hints += r->stats.hints;
    wall += r->wall_time_s;
    sim += r->stats.teach_time_s;
    for (const auto& [type, _] : rate) {
      k[type] += r->stats.errors.count(type) ? r->stats.errors.at(type) : 0;
      n[type] += r->stats.opportunities.count(type) ? r->stats.opportunities.at(type) : 0;
    }
    ersa::op::GestureAudit a;
    if (auto log = ersa::session::read_session_file(opt.out_dir + "/session.jsonl"))
      a = ersa::op::audit_gestures(*log, model, ersa::op::X_world_base(*scenario));
    intended += a.intended;
    recognized += a.recognized;
    false_gestures += a.false_gestures;
    std::printf("seed %2d: %6.1f s simulated, %5.1f s wall (%.1fx), hints %d, undos %d, finished %d, reference %s, gestures %d/%d%s%s\n",
                s, r->stats.teach_time_s, r->wall_time_s, r->stats.teach_time_s / r->wall_time_s, r->stats.hints, r->stats.undos,
                r->stats.finished, ok ? "yes" : "no", a.recognized, a.intended,
                r->stats.notes.empty() ? "" : "; ", r->stats.notes.empty() ? "" : r->stats.notes.front().c_str());
    std::fflush(stdout);
  }
  const int ran = seeds - failed;
  std::printf("\n%s, seeds %d..%d: %d sessions (%d failed to start)\n", profile_name.c_str(), first, first + seeds - 1, ran, failed);
  std::printf("  reference structure within tolerance and no hints: %d/%d; finished every case: %d/%d; hints %d\n", matches, ran,
              finished, ran, hints);
  std::printf("  wall time per session %.2f s, simulated %.2f s: %.2fx real time\n", ran ? wall / ran : 0.0, ran ? sim / ran : 0.0,
              wall > 0 ? sim / wall : 0.0);
  std::printf("  gestures recognized as meant: %d/%d (%.2f %%), false gestures %d\n", recognized, intended,
              intended ? 100.0 * recognized / intended : 0.0, false_gestures);
  for (const auto& [type, p] : rate)
    std::printf("  %-16s %4d of %4d opportunities (%.3f, configured %.3f), two-sided binomial p = %.3g\n", type.c_str(), k[type],
                n[type], n[type] ? double(k[type]) / n[type] : 0.0, p, ersa::op::binomial_two_sided_p(k[type], n[type], p));
  return 0;
}
