// ersa train SCENARIO.yaml [--port 8080] [--bind 127.0.0.1] [--out DIR] [--tutorial] [--seed N]
//            [--schedule FILE] [--quit-after S]
// ersa replay RUN_DIR [--port 8080] [--bind 127.0.0.1] [--quit-after S]
#include <atomic>
#include <chrono>
#include <thread>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "system_settings.hpp"
#include "data/data_dir.hpp"
#include "operator/plan.hpp"
#include "operator/virtual_operator.hpp"
#include "study/cell_run.hpp"
#include "study/cell_views.hpp"
#include "study/pacu.hpp"
#include "study/result_json.hpp"
#include "study/schedule.hpp"
#include "train/replay_session.hpp"
#include "train/server.hpp"
#include "train/train_session.hpp"
#include "train/tutorial.hpp"
#include "task/scenario_yaml.hpp"

namespace ersa::cli {
namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

// Serves the page for a session until Ctrl-C or quit_after wall-clock seconds; prints the URL.
int serve(train::StreamSession& session, const std::string& bind, int port_option, const std::string& web_root,
          double quit_after, const char* me, const std::string& what) {
  train::ServerConfig sc;
  sc.bind = bind;
  sc.port = static_cast<unsigned short>(port_option);
  sc.web_root = web_root;
  train::Server server(sc, session);
  unsigned short port = 0;
  try {
    port = server.listen();
  } catch (const std::exception& e) {
    return std::cerr << me << e.what() << "\n", kExitUsage;
  }
  const bool loopback = bind == "127.0.0.1" || bind == "::1";
  std::cout << me << "open http://" << (bind == "0.0.0.0" ? "127.0.0.1" : bind) << ":" << port << "/\n"
            << me << "listening on " << bind << ":" << port
            << (loopback ? " (this machine only; --bind 0.0.0.0 to allow others)" : " (reachable from other machines)") << "\n"
            << me << what << std::endl;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::atomic<bool> stop{false};
  const auto t0 = std::chrono::steady_clock::now();
  std::thread watch([&] {
    while (!stop) {
      if (g_stop || (quit_after > 0 && std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > quit_after))
        stop = true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });
  server.run(stop, [me](const std::string& line) { std::cout << me << line << std::endl; });
  watch.join();
  const auto& st = server.stats();
  std::cout << me << "step loop busy " << (st.wall_s > 0 ? 100.0 * st.step_busy_s / st.wall_s : 0) << "% of wall time, "
            << st.state_messages << " state messages, " << st.behind_batches << " stalls over 0.1 s dropped" << std::endl;
  return kExitOk;
}
}  // namespace

void add_train(CLI::App& root, Command& cmd) {
  auto* app = root.add_subcommand(
      "train",
      "Training mode: a person guides the simulated arm with the mouse in a web page, makes the haptic\n"
      "gestures and presses the gripper's buttons, with the same recognizer and programmer as `ersa teach`.\n"
      "Serves the page and a WebSocket on --bind:--port (127.0.0.1 by default: this machine only) and prints\n"
      "the URL. Writes DIR/session.jsonl (source trainee; `ersa program` replays it), program.json, .dot,\n"
      "feedback.jsonl, programs.jsonl, teach.json, result.json (after Score), scenario.yaml. Ctrl-C ends the session.");
  struct Options {
    std::string scenario, out = "train-session", bind = "127.0.0.1", plan, schedule, tutorial_file, web_root;
    int port = 8080;
    std::uint64_t seed = 1;
    bool tutorial = false;
    double quit_after = 0;
    std::optional<double> motion;
    std::vector<std::string> overrides;
  };
  auto o = std::make_shared<Options>();
  app->add_option("scenario", o->scenario, "scenario YAML")->required();
  app->add_option("--port", o->port, "TCP port (0: any free port)")->capture_default_str();
  app->add_option("--bind", o->bind, "address to listen on (0.0.0.0: every interface)")->capture_default_str();
  app->add_option("-o,--out", o->out, "output directory")->capture_default_str();
  app->add_flag("--tutorial", o->tutorial, "start with the tutorial (also a button in the page)");
  app->add_option("-s,--seed", o->seed, "perception seed (session header)")->capture_default_str();
  app->add_option("--plan", o->plan, "teaching plan for the hints (default: SCENARIO.plan.yaml beside the scenario)");
  app->add_option("--schedule", o->schedule, "test schedule of Score (default: scenarios/schedules/mixed8_cross1_occupied.yaml)");
  app->add_option("--tutorial-file", o->tutorial_file, "tutorial steps (default: scenarios/tutorial.yaml)");
  app->add_option("--web-root", o->web_root, "the page's files (default: the installed web/)");
  app->add_option("--quit-after", o->quit_after, "end the session after this many wall-clock seconds (0: run until Ctrl-C)");
  add_motion_option(app, o->motion, "the session");
  add_set_option(app, o->overrides);
  cmd.app = app;
  cmd.run = [o]() {
    const char* me = "ersa train: ";
    if (o->port < 0 || o->port > 65535) return std::cerr << me << "--port must be 0..65535\n", kExitUsage;
    if (const std::string e = motion_rate_error(o->motion); !e.empty()) return std::cerr << me << e << "\n", kExitUsage;
    if (!(o->quit_after >= 0.0)) return std::cerr << me << "--quit-after: expected seconds >= 0, got " << o->quit_after << "\n", kExitUsage;
    auto conf = study::load_run_configuration(o->scenario, o->overrides);
    if (!conf) return std::cerr << me << conf.error().message << "\n", kExitUsage;
    const task::Scenario* scenario = &conf->scenario;
    std::optional<op::Plan> plan;
    const std::string plan_path = o->plan.empty() ? op::plan_path_for_scenario(o->scenario) : o->plan;
    if (std::filesystem::exists(plan_path) || !o->plan.empty()) {
      auto p = op::load_plan_file(plan_path);
      if (!p) return std::cerr << me << p.error().message << "\n", kExitUsage;
      plan = *p;
    }
    const std::string tut_path = o->tutorial_file.empty() ? ersa::data::path("scenarios/tutorial.yaml") : o->tutorial_file;
    auto tutorial = train::load_tutorial_file(tut_path);
    if (!tutorial) return std::cerr << me << tutorial.error().message << "\n", kExitUsage;
    task::Scenario test = *scenario;
    const std::string schedule =
        o->schedule.empty() ? ersa::data::path("scenarios/schedules/mixed8_cross1_occupied.yaml") : o->schedule;
    if (auto r = study::apply_schedule_file(test, schedule); !r) return std::cerr << me << r.error().message << "\n", kExitUsage;
    const std::string web_root = o->web_root.empty() ? ersa::data::path("web") : o->web_root;
    if (!std::filesystem::exists(web_root + "/index.html"))
      return std::cerr << me << web_root << "/index.html: the page is missing\n", kExitUsage;

    std::error_code ec;
    std::filesystem::create_directories(o->out, ec);
    if (ec) return std::cerr << me << "cannot create " << o->out << ": " << ec.message() << "\n", kExitUsage;
    const task::Scenario used = plan ? op::teaching_scenario(*scenario, *plan) : *scenario;
    if (!write_file_atomic(o->out + "/scenario.yaml", task::scenario_to_yaml(used))) return kExitUsage;
    {
      study::RunConfiguration resolved = *conf;
      resolved.scenario = used;
      if (auto saved = study::save_configuration(resolved, o->out); !saved)
        return std::cerr << me << saved.error().message << "\n", kExitUsage;
    }

    train::TrainConfig cfg;
    cfg.seed = o->seed;
    cfg.out_dir = o->out;
    cfg.motion_rate_hz = o->motion.value_or(0.0);
    cfg.scenario_name = "scenario.yaml";  // the copy beside session.jsonl, relative to its folder
    cfg.settings = session_settings(conf->system);
    train::TrainSession session(used, cfg, plan ? &*plan : nullptr, &*tutorial);
    const std::string out = o->out;
    const study::CellRunConfig run_config = conf->cell_run_config();
    const auto perception_config = conf->system.perception;
    session.set_score_fn([test, schedule, out, run_config, perception_config](const Program& program, int hints, int undos) {
      auto run = study::run_in_cell(test, program, study::wrist_camera_perception_factory(test.random_seed, perception_config),
                                    run_config);
      if (!run) return nlohmann::json{{"error", run.error().message}};
      study::ResultMeta meta;
      meta.scenario_file = "scenario.yaml";  // relative to the output folder, where both are written
      meta.program_file = "program.json";
      meta.schedule = schedule;
      meta.seed = test.random_seed;
      meta.perception = "wrist_camera";
      const study::Rubric rubric = study::Rubric::default_rubric();
      study::RunReport r = study::run_report(*run, meta, rubric);
      study::PacuInput in;
      in.program = r.pacu.program;
      in.hints = hints;
      in.self_corrections = undos;
      r.pacu.level = study::pacu_level(rubric, in);
      r.pacu.hints = hints;
      r.pacu.self_corrections = undos;
      r.pacu.note = "hints counted from the page's 'Ask for a hint' button";
      return nlohmann::json(study::to_json(r));
    });
    if (o->tutorial) session.start_tutorial();

    if (const int rc = serve(session, o->bind, o->port, web_root, o->quit_after, me,
                             "writing " + o->out + "/ ; Ctrl-C ends the session");
        rc != kExitOk)
      return rc;
    session.finish();
    std::cout << "ersa train: session ended after " << session.time() << " s simulated -> " << o->out << std::endl;
    return kExitOk;
  };
}

ERSA_REGISTER_COMMAND(65, add_train);

void add_replay(CLI::App& root, Command& cmd) {
  auto* app = root.add_subcommand(
      "replay",
      "Watch a recorded run or teaching session in the training page: the cell as it moved, a time slider\n"
      "with play/pause, the program diagram with the state the program was in highlighted (and a session's\n"
      "feedback). DIR is the output of `ersa run|teach|train --motion HZ --out DIR` (it needs motion.jsonl,\n"
      "program.json, scenario.yaml and trace.jsonl or feedback.jsonl).\n"
      "Serves the page on --bind:--port and prints the URL; every page only watches. Ctrl-C ends it.");
  struct Options {
    std::string dir, bind = "127.0.0.1", web_root;
    int port = 8080;
    double quit_after = 0;
  };
  auto o = std::make_shared<Options>();
  app->add_option("dir", o->dir, "a run's output directory")->required();
  app->add_option("--port", o->port, "TCP port (0: any free port)")->capture_default_str();
  app->add_option("--bind", o->bind, "address to listen on (0.0.0.0: every interface)")->capture_default_str();
  app->add_option("--web-root", o->web_root, "the page's files (default: the installed web/)");
  app->add_option("--quit-after", o->quit_after, "stop after this many wall-clock seconds (0: run until Ctrl-C)");
  cmd.app = app;
  cmd.run = [o]() {
    const char* me = "ersa replay: ";
    if (o->port < 0 || o->port > 65535) return std::cerr << me << "--port must be 0..65535\n", kExitUsage;
    if (!(o->quit_after >= 0.0)) return std::cerr << me << "--quit-after: expected seconds >= 0, got " << o->quit_after << "\n", kExitUsage;
    const std::string web_root = o->web_root.empty() ? ersa::data::path("web") : o->web_root;
    if (!std::filesystem::exists(web_root + "/index.html"))
      return std::cerr << me << web_root << "/index.html: the page is missing\n", kExitUsage;
    std::unique_ptr<train::ReplaySession> session;
    try {
      session = std::make_unique<train::ReplaySession>(o->dir);
    } catch (const std::exception& e) {
      return std::cerr << me << e.what() << "\n", kExitUsage;
    }
    char what[160];
    std::snprintf(what, sizeof what, "replaying %.1f s (%zu frames, %zu transitions); Ctrl-C ends it", session->duration(),
                  session->motion().frames.size(), session->steps().size());
    return serve(*session, o->bind, o->port, web_root, o->quit_after, me, what);
  };
}

ERSA_REGISTER_COMMAND(66, add_replay);

}  // namespace ersa::cli
