// ersa teach SCENARIO.yaml --profile NAME --seed N --out DIR [--plan PLAN.yaml] [--no-keyframes] [--motion HZ]
#include <cmath>
#include "data/data_dir.hpp"
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "cli_common.hpp"
#include "ersa/fields_json.hpp"
#include "study/teach_report.hpp"
#include "system_settings.hpp"
#include "ersa/program_json.hpp"
#include "operator/plan_places.hpp"
#include "operator/program_compare.hpp"
#include "operator/session_audit.hpp"
#include "ersa/session_log.hpp"
#include "robot/robot_model.hpp"
#include "operator/replay.hpp"
#include "operator/virtual_operator.hpp"
#include "task/scenario_yaml.hpp"

namespace ersa::cli {

void add_teach(CLI::App& root, Command& cmd) {
  auto* app = root.add_subcommand(
      "teach",
      "One simulated participant teaches the scenario's task: a virtual operator guides the physical arm\n"
      "by hand, makes haptic gestures and presses buttons, following the scenario's teaching plan\n"
      "(SCENARIO.plan.yaml) with the behaviour of a profile (scenarios/profiles/NAME.yaml).\n"
      "Writes DIR/session.jsonl (with intent annotations), program.json, program.dot, feedback.jsonl,\n"
      "programs.jsonl (the program after each change), teach.json (teach_time_s, hints, undos, errors by type), scenario.yaml (as used),\n"
      "reference.json (the reference program compared with, when there is one) and keyframes/.");
  struct Options {
    std::string scenario, profile = "typical", plan, out, reference;
    std::uint64_t seed = 1;
    bool no_keyframes = false, progress = false;
    std::optional<double> motion;
    std::vector<std::string> overrides;
  };
  auto o = std::make_shared<Options>();
  app->add_option("scenario", o->scenario, "scenario YAML")->required();
  app->add_option("--profile", o->profile, "profile name (scenarios/profiles/NAME.yaml) or a .yaml path")->capture_default_str();
  app->add_option("-s,--seed", o->seed, "session seed (everything random comes from it)")->capture_default_str();
  app->add_option("-o,--out", o->out, "output directory")->required();
  app->add_option("--plan", o->plan, "teaching plan (default: SCENARIO.plan.yaml beside the scenario, else the shipped plan)");
  app->add_option("--reference", o->reference, "reference program to compare with (default: scenarios/programs/NAME.json)");
  app->add_flag("--no-keyframes", o->no_keyframes, "do not render study-camera keyframes");
  app->add_flag("--progress", o->progress, "progress on stderr also when it is not a terminal (a line per case, test run and 30 simulated seconds)");
  add_motion_option(app, o->motion, "the session");
  add_set_option(app, o->overrides);
  cmd.app = app;
  cmd.run = [o]() {
    if (const std::string e = motion_rate_error(o->motion); !e.empty()) return std::cerr << "ersa teach: " << e << "\n", kExitUsage;
    auto conf = study::load_run_configuration(o->scenario, o->overrides);
    if (!conf) {
      std::cerr << "ersa teach: " << conf.error().message << "\n";
      return kExitUsage;
    }
    const task::Scenario* scenario = &conf->scenario;
    // No plan beside the scenario: the shipped plan, whose places follow the layout.
    const std::string plan_file = o->plan.empty() ? op::plan_path_for_scenario(o->scenario) : o->plan;
    auto plan = op::load_plan_file(plan_file);
    if (!plan) {
      std::cerr << "ersa teach: " << plan.error().message << "\n";
      return kExitUsage;
    }
    auto profile = op::load_profile_file(op::profile_path(o->profile));
    if (!profile) {
      std::cerr << "ersa teach: " << profile.error().message << "\n";
      return kExitUsage;
    }
    try {  // a layout the plan cannot reach: said before anything is written
      const auto model = robot::RobotModel::load(world::resolve_urdf_path(*scenario));
      const auto reach = op::check_plan_reachable(*plan, op::teaching_scenario(*scenario, *plan), model, plan_file);
      if (!reach.ok) {
        std::cerr << "ersa teach: " << reach.message << "\n";
        return kExitUsage;
      }
    } catch (const std::exception& e) {
      std::cerr << "ersa teach: " << e.what() << "\n";
      return kExitUsage;
    }
    std::filesystem::create_directories(o->out);
    const task::Scenario used = op::teaching_scenario(*scenario, *plan);
    if (!write_file_atomic(o->out + "/scenario.yaml", task::scenario_to_yaml(used))) return kExitUsage;
    {
      study::RunConfiguration resolved = *conf;
      resolved.scenario = used;
      if (auto saved = study::save_configuration(resolved, o->out); !saved) {
        std::cerr << "ersa teach: " << saved.error().message << "\n";
        return kExitUsage;
      }
    }
    op::TeachOptions opt;
    opt.seed = o->seed;
    opt.out_dir = o->out;
    opt.scenario_name = "scenario.yaml";  // the copy beside session.jsonl, relative to its folder
    opt.keyframes = !o->no_keyframes;
    opt.motion_rate_hz = o->motion.value_or(0.0);
    opt.settings = session_settings(conf->system);
    opt.plan_file = plan_file;
    // On a terminal one line rewritten in place; in a log (--progress) a line when the case or the
    // test runs change and every 30 simulated seconds.
    const bool tty = isatty(2);
    op::TeachProgress shown{-1e9, "\n", -1, -1, -1, -1};
    if (tty || o->progress)
      opt.progress = [tty, &shown](const op::TeachProgress& p) {
        if (!tty && p.plan_case == shown.plan_case && p.test_runs == shown.test_runs && p.t < shown.t + 30.0) return;
        std::cerr << (tty ? "\r\033[K" : "") << "ersa teach: t=" << int(p.t) << " s, case " << (p.plan_case.empty() ? "-" : p.plan_case)
                  << ", " << p.commands_applied << " commands, " << p.hints << " hints, " << p.undos << " undos, "
                  << p.test_runs << " test runs" << (tty ? "" : "\n") << std::flush;
        shown = p;
      };
    auto r = op::teach(*scenario, *plan, *profile, opt);
    if (tty) std::cerr << "\n";
    if (!r) {
      std::cerr << "ersa teach: " << r.error().message << "\n";
      return kExitUsage;
    }
    auto w = op::write_program_outputs(o->out, r->program, r->feedback, r->program_versions);
    if (!w) {
      std::cerr << "ersa teach: " << w.error().message << "\n";
      return kExitUsage;
    }
    const auto& s = r->stats;
    study::TeachReport j;
    j.source = "simulated";
    j.teach_time_s = s.teach_time_s;
    j.hints = s.hints;
    j.undos = s.undos;
    j.errors = s.errors;
    j.error_opportunities = s.opportunities;
    j.errors_unnoticed = s.unnoticed;
    j.profile = profile->name;
    j.seed = o->seed;
    j.finished = s.finished;
    j.hints_by_kind = s.hints_by_kind;
    j.repairs = s.repairs;
    j.test_runs = s.test_runs;
    j.outcome = s.outcome;
    j.gave_up = s.gave_up;
    j.commands_applied = s.commands_applied;
    j.gestures_performed = s.gestures_performed;
    j.buttons = s.buttons;
    j.runs = s.runs;
    j.final_run_end = s.final_run_end;
    j.physics_faults = r->physics_faults;
    j.keyframes = s.keyframes;
    j.wall_time_s = r->wall_time_s;
    j.notes = s.notes;
    j.states = int(r->program.states().size());
    j.transitions = int(r->program.transitions().size());
    // The log audited against its own annotations: what the recognizer made of the gestures meant.
    if (auto log = session::read_session_file(o->out + "/session.jsonl")) {
      j.gestures = op::gesture_audit_json(*log, op::X_world_base(*scenario), conf->system.recognizer,
                                            Interface::make(conf->system.interface).value().gestures());
    }
    std::string ref = o->reference;
    if (ref.empty()) ref = ersa::data::path("scenarios/programs/" + used.name + ".json");
    if (std::filesystem::exists(ref)) {
      auto rp = load_program_file(ref);
      if (rp) {
        const auto tol = op::reference_comparison_tolerance();
        const auto c = op::compare_programs(r->program, *rp, tol);
        // A copy beside teach.json: paths in outputs are relative to the output folder and exist.
        std::error_code ec;
        std::filesystem::copy_file(ref, o->out + "/reference.json", std::filesystem::copy_options::overwrite_existing, ec);
        if (ec) {
          std::cerr << "ersa teach: cannot copy the reference program " << ref << " to " << o->out << "/reference.json: " << ec.message() << "\n";
          return kExitUsage;
        }
        j.reference = {{"file", "reference.json"}, {"same_structure", c.same_structure}, {"poses_within_tolerance", c.poses_within_tolerance},
                       {"max_position_error_m", c.max_position_error_m}, {"max_angle_error_rad", c.max_angle_error_rad},
                       {"differences", c.differences}};
      }
    }
    if (!write_file_atomic(o->out + "/teach.json", fields::JsonWriter::write(j).dump(2) + "\n")) return kExitUsage;
    std::cout << "taught in " << s.teach_time_s << " s simulated (" << r->wall_time_s << " s wall): "
              << r->program.states().size() << " states, " << r->program.transitions().size() << " transitions, "
              << s.hints << " hints, " << s.undos << " undos -> " << o->out << "\n";
    return kExitOk;
  };
}

ERSA_REGISTER_COMMAND(60, add_teach);

}  // namespace ersa::cli
