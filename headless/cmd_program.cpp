// ersa program SESSION.jsonl --scenario SCENARIO.yaml --out DIR
#include <iostream>
#include <memory>

#include "cli_common.hpp"
#include "ersa/session_log.hpp"
#include "operator/replay.hpp"
#include "world/scenario_yaml.hpp"

namespace ersa::cli {

void add_program(CLI::App& root, Command& cmd) {
  auto* app = root.add_subcommand(
      "program",
      "Replay a programming session in the simulated cell and rebuild the ERSA program from it: the arm\n"
      "follows the recorded joint angles, buttons are pressed at their recorded times, perception is the\n"
      "wrist camera's. Gestures are recognized from the joint angles alone (annotations are ignored).\n"
      "Writes DIR/program.json, DIR/program.dot and DIR/feedback.jsonl (docs/operator.md).");
  struct Options {
    std::string session, scenario, out;
  };
  auto o = std::make_shared<Options>();
  app->add_option("session", o->session, "session log (JSON Lines, docs/formats/session.md)")->required();
  app->add_option("--scenario", o->scenario, "scenario YAML the session was recorded in (for `ersa teach`: DIR/scenario.yaml)")->required();
  app->add_option("--out", o->out, "output directory")->required();
  cmd.app = app;
  cmd.run = [o]() {
    auto log = session::read_session_file(o->session);
    if (!log) {
      std::cerr << "ersa program: " << log.error().message << "\n";
      return kExitUsage;
    }
    auto scenario = world::load_scenario_file(o->scenario);
    if (!scenario) {
      std::cerr << "ersa program: " << scenario.error().message << "\n";
      return kExitUsage;
    }
    auto r = op::replay_session(*log, *scenario);
    if (!r) {
      std::cerr << "ersa program: " << o->session << ": " << r.error().message << "\n";
      return kExitUsage;
    }
    auto w = op::write_program_outputs(o->out, r->program, r->feedback);
    if (!w) {
      std::cerr << "ersa program: " << w.error().message << "\n";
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
