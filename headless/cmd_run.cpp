// ersa run SCENARIO.yaml --program PROGRAM.json --out DIR [--schedule FILE | --arrivals dip,place,...]
//          [--seed N] [--no-keyframes] [--frames] [--time-limit S] [--perception wrist_camera|ground_truth] [--rubric FILE]
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "cli_common.hpp"
#include "config/fields_yaml.hpp"
#include "ersa/program_json.hpp"
#include "ersa/validator.hpp"
#include "study/cell_run.hpp"
#include "study/cell_views.hpp"
#include "study/configuration.hpp"
#include "study/pacu.hpp"
#include "study/result_json.hpp"
#include "study/run_video.hpp"
#include "render/frame_io.hpp"
#include "study/schedule.hpp"
#include "task/scenario_yaml.hpp"
#include "cell/motion_recorder.hpp"
#include "world/world.hpp"

namespace ersa::cli {

namespace {

struct RunArgs {
  std::string scenario, program, out, schedule, arrivals, perception = "wrist_camera", rubric;
  std::uint64_t seed = 0;
  bool seed_given = false, frames = false, video = false, video_wrist = false, progress = false, no_keyframes = false;
  std::optional<double> time_limit, idle_timeout, motion_rate;
  std::vector<std::string> overrides;
};

int run_command(const RunArgs& a) {
  const char* me = "ersa run: ";
  if (const std::string e = motion_rate_error(a.motion_rate); !e.empty()) return std::cerr << me << e << "\n", kExitUsage;
  std::vector<std::string> overrides = a.overrides;
  if (a.time_limit) overrides.insert(overrides.begin(), "system.run.time_limit=" + fields::format_number(*a.time_limit));
  if (a.idle_timeout) overrides.insert(overrides.begin(), "system.run.idle_timeout=" + fields::format_number(*a.idle_timeout));
  auto conf = study::load_run_configuration(a.scenario, overrides);
  if (!conf) {
    // --time-limit and --idle-timeout are settings given the short way: a refusal names the option.
    std::string msg = conf.error().message;
    const auto name_option = [&](bool given, const std::string& setting, const std::string& option) {
      // "--set KEY:1:1: KEY: why" -> "--option (KEY): why"
      const std::string from = "--set " + setting + ":1:1: " + setting + ": ";
      if (given && msg.rfind(from, 0) == 0) msg = option + " (" + setting + "): " + msg.substr(from.size());
    };
    name_option(a.time_limit.has_value(), "system.run.time_limit", "--time-limit");
    name_option(a.idle_timeout.has_value(), "system.run.idle_timeout", "--idle-timeout");
    return std::cerr << me << msg << "\n", kExitUsage;
  }
  task::Scenario* scenario = &conf->scenario;
  // Kept as given and written to DIR/program.json byte for byte: written again from the parsed
  // poses, a quaternion's last digit can change, and a rerun from DIR would not be the same run.
  std::string program_text;
  try {
    program_text = ersa::config::read_text_file(a.program, "program");
  } catch (const ersa::config::ConfigError& e) {
    return std::cerr << me << e.what() << "\n", kExitUsage;
  }
  auto program = parse_program_json(program_text, a.program);
  if (!program) return std::cerr << me << program.error().message << "\n", kExitUsage;
  if (!a.schedule.empty() && !a.arrivals.empty())
    return std::cerr << me << "give either --schedule or --arrivals, not both\n", kExitUsage;
  if (!a.schedule.empty())
    if (auto r = study::apply_schedule_file(*scenario, a.schedule); !r) return std::cerr << me << r.error().message << "\n", kExitUsage;
  if (!a.arrivals.empty())
    if (auto r = study::apply_arrival_list(*scenario, a.arrivals); !r) return std::cerr << me << r.error().message << "\n", kExitUsage;
  if (a.seed_given) scenario->random_seed = a.seed;
  if (const std::string p = task::check_scenario(*scenario); !p.empty()) return std::cerr << me << p << "\n", kExitUsage;
  study::Rubric rubric = study::Rubric::default_rubric();
  if (!a.rubric.empty()) {
    auto r = study::load_rubric_file(a.rubric);
    if (!r) return std::cerr << me << r.error().message << "\n", kExitUsage;
    rubric = *r;
  }
  study::PerceptionFactory perception;
  if (a.perception == "ground_truth") {
    perception = study::ground_truth_perception_factory();
  } else if (a.perception == "wrist_camera") {
    perception = study::wrist_camera_perception_factory(scenario->random_seed, conf->system.perception);
  } else {
    return std::cerr << me << "--perception: expected wrist_camera or ground_truth, got '" << a.perception << "'\n", kExitUsage;
  }

  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(a.out, ec);
  if (ec || !fs::is_directory(a.out)) return std::cerr << me << "cannot create " << a.out << "\n", kExitUsage;
  const fs::path dir(a.out);
  // Inputs first, so they are there whatever happens later.
  if (!write_file_atomic((dir / "scenario.yaml").string(), task::scenario_to_yaml(*scenario))) return kExitUsage;
  if (auto saved = study::save_configuration(*conf, dir.string()); !saved) return std::cerr << me << saved.error().message << "\n", kExitUsage;
  if (!write_file_atomic((dir / "program.json").string(), program_text)) return kExitUsage;
  if (!write_file_atomic((dir / "seed.txt").string(), std::to_string(scenario->random_seed) + "\n")) return kExitUsage;

  study::CellRunConfig cfg = conf->cell_run_config();
  const bool tty = isatty(2);
  // --progress when stderr is a log: a line at most every 10 simulated seconds (on a terminal one
  // line rewritten at every transition).
  double next_progress_t = 0.0;
  std::ofstream live((dir / "trace.jsonl.partial").string(), std::ios::trunc);
  // Keyframes from the study camera after every transition; with --frames, 10 frames per
  // simulated second. Rendering only reads the world, so results do not depend on it.
  if (!a.no_keyframes) fs::create_directories(dir / "keyframes", ec);
  if (a.frames) fs::create_directories(dir / "frames", ec);
  std::unique_ptr<study::CameraRecorder> keys, film, wrist;
  std::unique_ptr<study::RunVideo> video;
  std::string video_error;
  int frame_no = 0;
  constexpr double kFramePeriod = 0.1;  // s of simulated time: 10 frames per simulated second
  double next_frame_t = 0.0;
  if (a.video) video = std::make_unique<study::RunVideo>((dir / "run.mp4").string(), 1.0 / kFramePeriod);
  // The joint trajectory and object poses for replay (`ersa train --replay DIR`) and analysis.
  std::unique_ptr<cell::MotionRecorder> motion;
  std::string motion_error;
  cfg.on_physics_step = [&](const world::World& w) {
    if (a.motion_rate && !motion && motion_error.empty()) {
      try {
        motion = std::make_unique<cell::MotionRecorder>((dir / "motion.jsonl").string(), w, *a.motion_rate);
      } catch (const std::exception& e) {
        motion_error = e.what();
      }
    }
    if (motion) motion->sample(w);
    if ((!a.frames && !video) || w.time() + 1e-9 < next_frame_t) return;
    while (next_frame_t <= w.time() + 1e-9) next_frame_t += kFramePeriod;
    if (!film) film = std::make_unique<study::CameraRecorder>(w, "study");
    const cv::Mat& img = film->render(w);
    if (a.frames) {
      char name[32];
      std::snprintf(name, sizeof name, "%06d.png", frame_no++);
      ersa::render::write_png((dir / "frames" / name).string(), img);
    }
    if (video) {
      if (a.video_wrist && !wrist) wrist = std::make_unique<study::CameraRecorder>(w, "wrist");
      if (auto added = video->add(img, wrist ? wrist->render(w) : cv::Mat()); !added) {
        video_error = added.error().message;
        video.reset();
      }
    }
  };
  cfg.on_transition = [&](const StepRecord& r, const world::World& w, const task::Arrivals& arrivals) {
    if (!a.no_keyframes) {
      if (!keys) keys = std::make_unique<study::CameraRecorder>(w, "study");
      char name[160];
      std::snprintf(name, sizeof name, "%04d_%s.png", r.step, program->states()[r.to].name.c_str());
      keys->write_png(w, (dir / "keyframes" / name).string());
    }
    // Written as it happens, so a crash mid-run leaves the steps so far.
    live << nlohmann::json{{"step", r.step}, {"t", r.t}, {"from", program->states()[r.from].name},
                           {"to", program->states()[r.to].name}, {"outcome", std::string(to_string(r.outcome))}}
                .dump()
         << "\n"
         << std::flush;
    if (tty || (a.progress && w.time() >= next_progress_t)) {
      std::cerr << (tty ? "\r" : "") << me << "t=" << int(w.time()) << " s, " << r.step + 1 << " transitions, "
                << arrivals.arrived() << "/" << arrivals.schedule().size() << " arrived" << (tty ? "   " : "\n") << std::flush;
      next_progress_t = w.time() + 10.0;
    }
  };
  std::unique_ptr<world::World> final_world;
  auto out = study::run_in_cell(*scenario, *program, perception, cfg, &final_world);
  if (tty) std::cerr << "\n";
  if (!out) return std::cerr << me << out.error().message << "\n", kExitUsage;
  live.close();
  if (!write_file_atomic((dir / "trace.jsonl").string(), study::trace_to_jsonl(*program, out->run))) return kExitUsage;
  fs::remove(dir / "trace.jsonl.partial", ec);

  study::ResultMeta meta;
  // Relative to the output folder: the copies written above, so the folder reproduces the run.
  meta.scenario_file = "scenario.yaml";
  meta.program_file = "program.json";
  meta.schedule = !a.schedule.empty() ? a.schedule : !a.arrivals.empty() ? "--arrivals " + a.arrivals : "scenario";
  meta.seed = scenario->random_seed;
  meta.perception = a.perception;
  study::ImageCheckConfig image_check = conf->system.image_check;
  image_check.checker = conf->system.checker;  // the checker's own definitions of resting and upright
  meta.image_check = study::top_camera_check(*final_world, (dir / "top_final.png").string(), image_check);
  study::RunReport result = study::run_report(*out, meta, rubric);
  if (!a.no_keyframes) {
    result.keyframes.emplace();
    result.keyframes->available = true;
    result.keyframes->directory = "keyframes";
    result.keyframes->count = static_cast<int>(out->run.trace.size());
  }
  if (a.frames) result.frames = study::MediaReport{.available = true, .directory = "frames", .count = frame_no, .rate_hz = 1.0 / kFramePeriod};
  if (!video_error.empty()) return std::cerr << me << video_error << "\n", kExitUsage;
  if (motion && !motion->close()) motion_error = motion->error();
  if (!motion_error.empty()) return std::cerr << me << motion_error << "\n", kExitUsage;
  if (video) {
    video->close();
    result.video = study::VideoReport{.file = "run.mp4", .cameras = a.video_wrist ? "study+wrist" : "study", .frames = video->frames(),
                                      .width = video->width(), .height = video->height(), .fps = video->fps()};
  }
  result.validator.emplace();
  for (const auto& d : validate(*program)) result.validator->push_back({d.code, std::string(to_string(d.severity)), d.message});
  if (!write_file_atomic((dir / "result.json").string(), study::to_json(result).dump(2) + "\n")) return kExitUsage;
  std::cout << (dir / "result.json").string() << ": " << out->report.objects_correct << "/" << out->report.objects_total
            << " objects correct, end " << to_string(out->run.end) << " at t=" << out->sim_time << " s, PAC-U-style level "
            << result.pacu.level << " (project's own rubric)";
  if (result.image_check.value("available", false))
    std::cout << "; top-camera check " << (result.image_check.value("agree", false) ? "agrees with" : "DISAGREES with")
              << " ground truth";
  std::cout << "\n";
  return kExitOk;
}
}  // namespace

void add_run(CLI::App& root, Command& cmd) {
  auto* app = root.add_subcommand(
      "run",
      "Execute a program in the Bullet cell on a test schedule of arrivals and score it: writes DIR/result.json\n"
      "(objects_total, objects_correct, end_reason, per-object outcome and errors, PAC-U-style level -- the\n"
      "project's own rubric), DIR/trace.jsonl, the resolved config.yaml (scenario + system settings;\n"
      "scenario.yaml is its scenario part), program.json and seed.txt.\n"
      "Exit 0 when the run was carried out (whatever the score), 2 for bad input.");
  auto a = std::make_shared<RunArgs>();
  app->add_option("scenario", a->scenario, "scenario YAML file")->required();
  app->add_option("--program", a->program, "program JSON file")->required();
  app->add_option("-o,--out", a->out, "output directory (created)")->required();
  app->add_option("--schedule", a->schedule, "schedule YAML (sequence, occupied crosses, ranges, seed)");
  app->add_option("--arrivals", a->arrivals, "arrival classes in order, comma-separated (dip,place,...)");
  app->add_option("-s,--seed", a->seed, "random seed (the scenario's random_seed)")->each([a](const std::string&) { a->seed_given = true; });
  app->add_flag("--no-keyframes", a->no_keyframes, "do not write the study-camera keyframe after each transition (DIR/keyframes/)");
  app->add_flag("--frames", a->frames, "also write the study camera as PNG frames, 10 per simulated second (DIR/frames/)");
  app->add_flag("--video", a->video, "write DIR/run.mp4: the study camera, 10 frames per simulated second");
  app->add_flag("--video-wrist", a->video_wrist, "with --video: the wrist camera beside the study camera")->needs("--video");
  app->add_flag("--progress", a->progress, "progress on stderr also when it is not a terminal (a line every 10 simulated seconds)");
  add_motion_option(app, a->motion_rate, "the run");
  app->add_option("--time-limit", a->time_limit, "simulated seconds before the run is stopped (system.run.time_limit, default 900)");
  app->add_option("--idle-timeout", a->idle_timeout, "simulated seconds without a transition that end the run (system.run.idle_timeout, default 5)");
  add_set_option(app, a->overrides);
  app->add_option("--perception", a->perception, "wrist_camera (default, the study's) or ground_truth (physics)");
  app->add_option("--rubric", a->rubric, "PAC-U-style rubric YAML (default: docs/scoring.md)");
  cmd.app = app;
  cmd.run = [a]() { return run_command(*a); };
}

ERSA_REGISTER_COMMAND(50, add_run);

}  // namespace ersa::cli
