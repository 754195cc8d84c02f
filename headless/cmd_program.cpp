// ersa program SESSION.jsonl --scenario SCENARIO.yaml --out DIR
#include "operator/session_audit.hpp"
#include "operator/virtual_operator.hpp"
#include "robot/robot_model.hpp"
#include <nlohmann/json.hpp>
#include <iostream>
#include <unistd.h>
#include <memory>

#include "cli_common.hpp"
#include "ersa/feedback.hpp"
#include "ersa/fields_json.hpp"
#include "study/teach_report.hpp"
#include "system_settings.hpp"
#include "ersa/session_log.hpp"
#include "operator/replay.hpp"
#include "task/scenario_yaml.hpp"

namespace ersa::cli {

void add_program(CLI::App& root, Command& cmd) {
  auto* app = root.add_subcommand(
      "program",
      "Replay a programming session in the simulated cell and rebuild the ERSA program from it: the arm\n"
      "follows the recorded joint angles, buttons are pressed at their recorded times, perception is the\n"
      "wrist camera's. Gestures are recognized from the joint angles alone (annotations are ignored).\n"
      "Writes DIR/program.json, DIR/program.dot, DIR/feedback.jsonl, DIR/programs.jsonl (the program after\n"
      "each change), DIR/teach.json (session length, undos; hints, errors and gesture accuracy when the log\n"
      "has intent annotations), scenario.yaml (as used), config.yaml and with --motion HZ DIR/motion.jsonl, so that `ersa replay DIR` shows the\n"
      "replay (docs/operator.md).");
  struct Options {
    std::string session, scenario, out;
    std::vector<std::string> overrides;
    std::optional<double> motion;
    bool progress = false;
  };
  auto o = std::make_shared<Options>();
  app->add_option("session", o->session, "session log (JSON Lines, docs/formats/session.md)")->required();
  app->add_option("--scenario", o->scenario, "scenario YAML the session was recorded in (for `ersa teach`: DIR/scenario.yaml)")->required();
  app->add_option("-o,--out", o->out, "output directory")->required();
  add_set_option(app, o->overrides);
  add_motion_option(app, o->motion, "the replay");
  app->add_flag("--progress", o->progress, "progress on stderr also when it is not a terminal (a line per 30 s of the session)");
  cmd.app = app;
  cmd.run = [o]() {
    if (const std::string e = motion_rate_error(o->motion); !e.empty()) return std::cerr << "ersa program: " << e << "\n", kExitUsage;
    auto log = session::read_session_file(o->session);
    if (!log) {
      std::cerr << "ersa program: " << log.error().message << "\n";
      return kExitUsage;
    }
    auto conf = study::load_run_configuration(o->scenario, o->overrides);
    if (!conf) {
      std::cerr << "ersa program: " << conf.error().message << "\n";
      return kExitUsage;
    }
    const task::Scenario* scenario = &conf->scenario;
    if (auto saved = study::save_configuration(*conf, o->out); !saved) {
      std::cerr << "ersa program: " << saved.error().message << "\n";
      return kExitUsage;
    }
    // The scenario as used (what `ersa replay DIR` builds the cell from, as for teach and run).
    if (!write_file_atomic(o->out + "/scenario.yaml", task::scenario_to_yaml(*scenario))) {
      std::cerr << "ersa program: cannot write " << o->out << "/scenario.yaml\n";
      return kExitUsage;
    }
    op::ReplayOptions ro;
    if (o->motion) ro.motion_rate_hz = *o->motion, ro.motion_path = o->out + "/motion.jsonl";
    // On a terminal one line rewritten in place; in a log (--progress) a line per 30 s of the session.
    const bool tty = isatty(2);
    double shown = -1e9;
    if (tty || o->progress)
      ro.progress = [tty, &shown](double t, double t_end) {
        if (t < shown + (tty ? 1.0 : 30.0) && t < t_end) return;
        shown = t;
        std::cerr << (tty ? "\r\033[K" : "") << "ersa program: t=" << int(t) << " of " << int(t_end) << " s" << (tty ? "" : "\n") << std::flush;
      };
    auto r = op::replay_session(*log, *scenario, session_settings(conf->system), ro);
    if (tty) std::cerr << "\n";
    if (!r) {
      std::cerr << "ersa program: " << o->session << ": " << r.error().message << "\n";
      return kExitUsage;
    }
    auto w = op::write_program_outputs(o->out, r->program, r->feedback, r->program_versions);
    if (!w) {
      std::cerr << "ersa program: " << w.error().message << "\n";
      return kExitUsage;
    }
    // teach.json from the log itself (what `ersa study --replay` scores): the session's length and
    // UNDO presses always; hints, errors and gesture accuracy only from intent annotations (a
    // recorded session without them leaves those unknown rather than zero).
    study::TeachReport j;
    j.source = "replay";
    j.session = o->session;
    j.teach_time_s = log->samples.empty() ? 0.0 : log->samples.back().t - log->samples.front().t;
    int undos = 0, runs = 0, buttons = 0;
    for (const auto& b : log->buttons) {
      const auto kind = ersa::command_kind_from_button(b.button);
      undos += kind == ersa::CommandKind::Undo, runs += kind == ersa::CommandKind::Run, ++buttons;
    }
    j.undos = undos;
    j.runs = runs;
    j.buttons = buttons;
    j.annotated = !log->annotations.empty();
    if (!log->annotations.empty()) {
      int hints = 0;
      std::map<std::string, int> by_kind;
      for (const auto& a : log->annotations)
        if (a.intent == "hint") {
          ++hints;
          if (a.data.contains("kind") && a.data["kind"].is_string()) ++by_kind[a.data["kind"].get<std::string>()];
        }
      j.hints = hints;
      if (!by_kind.empty()) j.hints_by_kind = by_kind;
      j.errors = op::logged_errors(*log);
      j.gestures = op::gesture_audit_json(*log, op::X_world_base(*scenario), conf->system.recognizer,
                                            Interface::make(conf->system.interface).value().gestures());
    }
    j.gestures_performed = r->gestures;
    j.physics_faults = r->physics_faults;
    j.states = int(r->program.states().size());
    j.transitions = int(r->program.transitions().size());
    if (!write_file_atomic(o->out + "/teach.json", fields::JsonWriter::write(j).dump(2) + "\n")) {
      std::cerr << "ersa program: cannot write " << o->out << "/teach.json\n";
      return kExitUsage;
    }
    std::cout << "replayed " << r->samples << " samples, " << r->buttons << " buttons, " << r->gestures
              << " gestures: program with " << r->program.states().size() << " states, "
              << r->program.transitions().size() << " transitions -> " << o->out << "/program.json\n";
    return kExitOk;
  };
}

ERSA_REGISTER_COMMAND(45, add_program);

}  // namespace ersa::cli
