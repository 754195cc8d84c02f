// layout_bench [--seed S] [--step M] [--only K] [--speed] [--set physics.KEY=VALUE ...]: the shipped plan taught by the expert profile in
// every layout variant of tests/operator/layout_variants.hpp (container, crosses, rectangle moved
// by --step m in each direction, turned rectangles), then the taught program run on a 4-object
// schedule (dip, place, place, dip; cross 1 occupied) with the wrist camera. One line per variant
// and the totals: variants whose program scored every object, wall time per session.
#include "ersa_source_dir.hpp"
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "layout_variants.hpp"
#include "physics_set.hpp"
#include "operator/plan.hpp"
#include "operator/profile.hpp"
#include "operator/virtual_operator.hpp"
#include "study/cell_run.hpp"
#include "study/cell_views.hpp"
#include "task/scenario_yaml.hpp"

// CPU time of this process (s): the figure that does not depend on the machine's load.
static double cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

int main(int argc, char** argv) {
  std::uint64_t seed = 1;
  double step = 0.05;
  int only = -1;
  bool speed = false;
  std::vector<std::string> sets;
  for (int i = 1; i < argc; ++i) {
    const bool has = i + 1 < argc;
    if (!std::strcmp(argv[i], "--seed") && has) seed = std::strtoull(argv[++i], nullptr, 10);
    else if (!std::strcmp(argv[i], "--step") && has) step = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--only") && has) only = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--speed")) speed = true;  // the speed settings of physics_set.hpp
    else if (!std::strcmp(argv[i], "--set") && has) sets.push_back(argv[++i]);
    else {
      std::fprintf(stderr, "usage: layout_bench [--seed S] [--step M] [--only K] [--speed] [--set physics.KEY=VALUE ...]\n");
      return 2;
    }
  }
  auto scenario = task::load_scenario_file(std::string(ERSA_SOURCE_DIR) + "/scenarios/dip_or_place.yaml");
  auto plan = ersa::op::load_plan_file(ersa::op::shipped_plan_path());
  auto profile = ersa::op::load_profile_file(ersa::op::profile_path("expert"));
  if (!scenario || !plan || !profile) {
    std::fprintf(stderr, "layout_bench: cannot load the scenario, plan or profile\n");
    return 2;
  }
  if (speed) speed_settings(scenario->physics);
  for (const auto& kv : sets)
    if (!set_physics(scenario->physics, kv)) return 2;
  std::printf("physics: %s\n", describe_speed(scenario->physics).c_str());
  const auto variants = ersa::op::test::layout_variants(*scenario, step);
  int all_correct = 0, ran = 0;
  double wall = 0, cpu = 0;
  for (int k = 0; k < int(variants.size()); ++k) {
    if (only >= 0 && k != only) continue;
    const auto& v = variants[std::size_t(k)];
    const double cpu0 = cpu_s();
    ersa::op::TeachOptions opt;
    opt.seed = seed;
    opt.keyframes = false;
    auto r = ersa::op::teach(v.scenario, *plan, *profile, opt);
    ++ran;
    if (!r) {
      std::printf("%2d %-30s: teach failed: %s\n", k, v.name.c_str(), r.error().message.c_str());
      continue;
    }
    wall += r->wall_time_s;
    task::Scenario s = v.scenario;
    s.arrivals.sequence = {"dip", "place", "place", "dip"};
    s.fixture("crosses").occupied = {1};
    auto out = study::run_in_cell(s, r->program, study::wrist_camera_perception_factory(11));
    if (!out) {
      std::printf("%2d %-30s: run failed: %s\n", k, v.name.c_str(), out.error().message.c_str());
      continue;
    }
    const double cpu_k = cpu_s() - cpu0;
    cpu += cpu_k;
    const bool ok = out->report.all_correct() && out->report.objects_total == 4;
    all_correct += ok;
    std::string bad;
    for (const auto& o : out->report.objects)
      if (o.outcome != study::Outcome::Correct) bad += " #" + std::to_string(o.arrival) + " " + std::string(study::to_string(o.outcome));
    std::printf("%2d %-30s: finished %d, hints %d, %d/%d correct, teach %.0f s simulated / %.1f s wall, teach + run %.1f s CPU%s%s\n", k,
                v.name.c_str(), r->stats.finished, r->stats.hints, out->report.objects_correct, out->report.objects_total,
                r->stats.teach_time_s, r->wall_time_s, cpu_k, bad.empty() ? "" : ";", bad.c_str());
    std::fflush(stdout);
  }
  std::printf("\nlayouts (step %.3f m, seed %llu): %d/%d variants scored every object; %.1f s wall per teach session, %.1f s CPU per variant\n",
              step, (unsigned long long)seed, all_correct, ran, ran ? wall / ran : 0.0, ran ? cpu / ran : 0.0);
  return all_correct == ran ? 0 : 1;
}
