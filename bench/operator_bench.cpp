// operator_bench [--seeds N] [--profile NAME]: wall time of expert teach sessions, the ratio of
// simulated to wall time, and how many match the reference program's structure.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "ersa/program_json.hpp"
#include "operator/program_compare.hpp"
#include "operator/virtual_operator.hpp"
#include "world/scenario_yaml.hpp"

int main(int argc, char** argv) {
  int seeds = 1;
  std::string profile_name = "expert";
  for (int i = 1; i + 1 < argc; ++i) {
    if (!std::strcmp(argv[i], "--seeds")) seeds = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--profile")) profile_name = argv[++i];
  }
  const std::string root = ERSA_SOURCE_DIR;
  auto scenario = world::load_scenario_file(root + "/scenarios/dip_or_place.yaml");
  auto plan = ersa::op::load_plan_file(root + "/scenarios/dip_or_place.plan.yaml");
  auto profile = ersa::op::load_profile_file(ersa::op::profile_path(profile_name));
  auto ref = ersa::load_program_file(root + "/scenarios/programs/dip_or_place.json");
  if (!scenario || !plan || !profile || !ref) {
    std::fprintf(stderr, "cannot load inputs\n");
    return 2;
  }
  int matches = 0;
  double wall = 0, sim = 0;
  for (int s = 1; s <= seeds; ++s) {
    ersa::op::TeachOptions opt;
    opt.seed = s;
    opt.keyframes = false;
    auto r = ersa::op::teach(*scenario, *plan, *profile, opt);
    if (!r) {
      std::fprintf(stderr, "seed %d: %s\n", s, r.error().message.c_str());
      continue;
    }
    const auto tol = ersa::op::reference_comparison_tolerance();
    const bool ok = ersa::op::compare_programs(r->program, *ref, tol).ok() && r->stats.hints == 0;
    matches += ok;
    wall += r->wall_time_s;
    sim += r->stats.teach_time_s;
    std::printf("seed %2d: %6.1f s simulated, %6.1f s wall (%.2fx real time), hints %d, undos %d, reference %s\n", s,
                r->stats.teach_time_s, r->wall_time_s, r->stats.teach_time_s / r->wall_time_s, r->stats.hints,
                r->stats.undos, ok ? "yes" : "no");
  }
  std::printf("%s: %d/%d sessions with the reference structure and no hints; %.1f s simulated per %.1f s wall (%.2fx)\n",
              profile_name.c_str(), matches, seeds, sim, wall, wall > 0 ? sim / wall : 0.0);
  return 0;
}
