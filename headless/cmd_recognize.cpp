// ersa recognize SESSION.jsonl [--json] [--all] [--config FILE]
#include <fstream>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "cli_common.hpp"
#include "study/configuration.hpp"
#include "ersa/interface.hpp"
#include "ersa/recognizer.hpp"
#include "ersa/session_log.hpp"
#include "robot/kinematics.hpp"
#include "robot/robot_data.hpp"
#include "robot/robot_model.hpp"

namespace ersa::cli {

void add_recognize(CLI::App& root, Command& cmd) {
  auto* app = root.add_subcommand(
      "recognize",
      "Find the haptic gestures (pin_down, pin_up, twist_cw, twist_ccw, circle) in a recorded or simulated\n"
      "session log, from the arm's joint angles alone (TCP pose by forward kinematics of the LWR IV model,\n"
      "robot base = world frame). Prints one line per gesture; --all also lists rejected near-gestures and\n"
      "plain guiding segments.");
  struct Options {
    std::string session, config, urdf, scenario;
    bool json = false, all = false;
    std::vector<std::string> overrides;
  };
  auto o = std::make_shared<Options>();
  app->add_option("session", o->session, "session log (JSON Lines, docs/formats/session.md)")->required();
  app->add_flag("--json", o->json, "print a JSON array of segments (kind, verdict, t_start, t_end, confidence, ...)");
  app->add_flag("--all", o->all, "include rejected and guiding segments");
  app->add_option("--config", o->config, "JSON file overriding recognizer thresholds (docs/gestures.md)");
  app->add_option("--urdf", o->urdf, "robot URDF (default: the shipped LWR IV + gripper)");
  app->add_option("--scenario", o->scenario, "take the recognizer settings and the interface's gestures from this run configuration's system: section");
  add_set_option(app, o->overrides);
  cmd.app = app;
  cmd.run = [o]() {
    auto log = session::read_session_file(o->session);
    if (!log) {
      std::cerr << "ersa recognize: " << log.error().message << "\n";
      return kExitUsage;
    }
    // The recognizer settings: the scenario's system section (or the defaults), then --set.
    study::RunConfiguration conf;
    if (!o->scenario.empty()) {
      auto loaded = study::load_run_configuration(o->scenario, o->overrides);
      if (!loaded) {
        std::cerr << "ersa recognize: " << loaded.error().message << "\n";
        return kExitUsage;
      }
      conf = *loaded;
    } else if (auto applied = study::apply_overrides(conf, o->overrides); !applied) {
      std::cerr << "ersa recognize: " << applied.error().message << "\n";
      return kExitUsage;
    }
    RecognizerConfig config = conf.system.recognizer;
    if (!o->config.empty()) {
      std::ifstream in(o->config);
      if (!in) {
        std::cerr << "ersa recognize: " << o->config << ": cannot open file\n";
        return kExitUsage;
      }
      nlohmann::json j;
      try {
        j = nlohmann::json::parse(in);
      } catch (const std::exception& e) {
        std::cerr << "ersa recognize: " << o->config << ": malformed JSON: " << e.what() << "\n";
        return kExitUsage;
      }
      auto c = recognizer_config_from_json(j, config);
      if (!c) {
        std::cerr << "ersa recognize: " << o->config << ": " << c.error().message << "\n";
        return kExitUsage;
      }
      config = *c;
    }
    std::optional<robot::RobotModel> loaded;
    try {
      loaded.emplace(robot::RobotModel::load(o->urdf.empty() ? robot::default_robot_urdf_path() : o->urdf));
    } catch (const std::exception& e) {
      std::cerr << "ersa recognize: " << e.what() << "\n";
      return kExitUsage;
    }
    const robot::RobotModel& model = *loaded;
    std::vector<std::string> names;
    for (int j : model.arm_joints()) names.push_back(model.joints()[static_cast<std::size_t>(j)].name);
    if (names != log->header.joints) {
      std::cerr << "ersa recognize: " << o->session << ": the session's joints are not the robot model's arm joints ("
                << model.source_path() << ")\n";
      return kExitUsage;
    }
    robot::RobotData data(model);
    // The gestures of the configuration's interface (system.interface): the paper's five, and the
    // interface gestures it uses.
    GestureRecognizer recognizer(config, Interface::make(conf.system.interface).value().gestures());
    std::vector<GestureEvent> events;
    for (const auto& s : log->samples) {
      robot::Vector7d q;
      for (int i = 0; i < 7; ++i) q[i] = s.q[i];
      MotionSample m{s.t, robot::X_base_tcp(model, data, q), s.q[6]};
      for (auto& e : recognizer.push(m)) events.push_back(std::move(e));
    }
    for (auto& e : recognizer.finish()) events.push_back(std::move(e));

    nlohmann::json out = nlohmann::json::array();
    int gestures = 0;
    for (const auto& e : events) {
      const bool gesture = e.verdict == SegmentVerdict::Gesture;
      gestures += gesture;
      if (!gesture && !o->all) continue;
      if (o->json) {
        out.push_back(to_json(e));
      } else {
        std::cout << std::fixed << std::setprecision(3) << std::setw(9) << e.t_start << " - " << std::setw(9)
                  << e.t_end << "  " << std::setw(9) << to_string(e.verdict) << "  " << std::setw(9)
                  << to_string(e.kind) << "  confidence " << std::setprecision(2) << e.confidence
                  << (e.reason.empty() ? "" : "  (" + e.reason + ")") << "\n";
      }
    }
    if (o->json) std::cout << out.dump(2) << "\n";
    else std::cout << o->session << ": " << log->samples.size() << " samples, " << gestures << " gesture(s)\n";
    return kExitOk;
  };
}

ERSA_REGISTER_COMMAND(40, add_recognize);

}  // namespace ersa::cli
