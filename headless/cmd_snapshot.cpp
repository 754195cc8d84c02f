// ersa snapshot SCENARIO.yaml --camera study|wrist|top --out FILE.png [--depth FILE.png]
//               [--pose home|initial | --joints q1,...,q7] [--seed N]
#include <cmath>
#include <iostream>
#include <sstream>

#include "cell/cameras.hpp"
#include "cell/world_scene.hpp"
#include "cli_common.hpp"
#include "operator/guiding_driver.hpp"
#include "operator/plan.hpp"
#include "operator/plan_places.hpp"
#include "study/configuration.hpp"
#include "render/frame_io.hpp"
#include "render/renderer.hpp"
#include "task/scenario_yaml.hpp"
#include "world/world.hpp"

namespace ersa::cli {
namespace {

// "q1,...,q7" in radians -> 7 values; an error message otherwise.
bool parse_joints(const std::string& text, std::vector<double>& q, std::string& error) {
  q.clear();
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t used = 0;
      const double v = std::stod(item, &used);
      while (used < item.size() && std::isspace(static_cast<unsigned char>(item[used]))) ++used;
      if (used != item.size() || !std::isfinite(v)) throw std::invalid_argument(item);
      q.push_back(v);
    } catch (const std::exception&) {
      error = "--joints: '" + item + "' is not a number (give 7 comma-separated angles in radians)";
      return false;
    }
  }
  if (q.size() != 7) {
    error = "--joints: got " + std::to_string(q.size()) + " values, the arm has 7 joints (q1,...,q7 in radians)";
    return false;
  }
  return true;
}

}  // namespace

void add_snapshot(CLI::App& root, Command& cmd) {
  auto* app = root.add_subcommand(
      "snapshot",
      "Render the scenario's scene with the arm where a session starts (the teaching plan's home, over the\n"
      "table; --pose initial: the scenario's initial_q; or --joints) with one of the cell's cameras and\n"
      "write a colour PNG (and a 16-bit depth PNG in mm) with a JSON sidecar of intrinsics and pose.\n"
      "Cameras: wrist (eye-in-hand D435), study (operator's side, like the paper's Fig. 1), top, plus any\n"
      "defined in the scenario's cameras section. See docs/cameras.md.");
  struct Args {
    std::string scenario, camera = "study", out, depth, joints, pose = "home", plan;
    std::uint64_t seed = 0;
    bool seed_given = false;
    std::vector<std::string> overrides;
  };
  auto a = std::make_shared<Args>();
  app->add_option("scenario", a->scenario, "scenario YAML file")->required();
  app->add_option("--camera", a->camera, "camera name (default: study)");
  app->add_option("-o,--out", a->out, "colour PNG to write (a .json sidecar is written next to it)")->required();
  app->add_option("--depth", a->depth, "also write depth as 16-bit PNG in millimetres (0 = invalid)");
  add_set_option(app, a->overrides);
  app->add_option("--joints", a->joints, "arm joint angles q1,...,q7 in radians (instead of --pose)");
  app->add_option("--pose", a->pose,
                  "home: the arm at the teaching plan's home, gripper down, as `ersa teach` and `ersa train` start "
                  "(default); initial: the scenario's robot.initial_q")
      ->check(CLI::IsMember({"home", "initial"}));
  app->add_option("--plan", a->plan, "teaching plan whose home --pose home uses (default: SCENARIO.plan.yaml beside the scenario, else the shipped plan)");
  app->add_option("-s,--seed", a->seed, "seed of the D435 depth noise (default: the scenario's random_seed)")
      ->each([a](const std::string&) { a->seed_given = true; });
  cmd.app = app;
  cmd.run = [a]() {
    auto fail = [](const std::string& msg) {
      std::cerr << "ersa snapshot: " << msg << "\n";
      return kExitUsage;
    };
    auto conf = study::load_run_configuration(a->scenario, a->overrides);
    if (!conf) return fail(conf.error().message);
    const task::Scenario* scenario = &conf->scenario;
    auto w = world::World::create(*scenario);
    if (!w) return fail(w.error().message);
    world::World& world = **w;
    const auto cameras = cell::cell_cameras(world.cell(), world.robot_model());
    const cell::CellCamera* cam = cell::find_camera(cameras, a->camera);
    if (!cam) return fail("--camera: unknown camera '" + a->camera + "' (known: " + cell::camera_names(cameras) + ")");
    if (a->joints.empty() && a->pose == "home") {
      // Where a session starts: the plan's home (a place in the scenario's layout), gripper
      // down at the participant's heading. The scenario's initial_q leans the arm away from the
      // table (its wrist camera sees only the floor).
      const std::string plan_path = a->plan.empty() ? op::plan_path_for_scenario(a->scenario) : a->plan;
      auto plan = op::load_plan_file(plan_path);
      if (!plan) return fail(plan.error().message);
      const Eigen::Vector3d home = op::resolve_place(plan->home_place, *scenario);
      const auto q = op::guiding_posture(world.robot_model(), world.X_world_base(), home, M_PI);
      if (!q) {
        std::ostringstream os;
        os << "--pose home: the plan's home (" << home.transpose() << ") m of " << plan_path << " is out of the arm's reach";
        return fail(os.str());
      }
      world.reset_arm(*q);
    }
    if (!a->joints.empty()) {
      std::vector<double> q;
      std::string error;
      if (!parse_joints(a->joints, q, error)) return fail(error);
      const auto& model = world.robot_model();
      world::Vector7d qv;
      for (int i = 0; i < 7; ++i) {
        if (q[i] < model.q_lower()[i] || q[i] > model.q_upper()[i]) {
          std::ostringstream os;
          os << "--joints: q" << i + 1 << " = " << q[i] << " rad is outside the joint limits [" << model.q_lower()[i] << ", "
             << model.q_upper()[i] << "] rad";
          return fail(os.str());
        }
        qv[i] = q[i];
      }
      world.reset_arm(qv);
    }
    const std::uint64_t seed = a->seed_given ? a->seed : world.cell().random_seed;
    cell::WorldScene scene(world);
    render::Renderer renderer;
    cell::CameraFrame frame;
    cell::render_camera(renderer, scene, *cam, !a->depth.empty(), seed, frame);
    try {
      render::write_colour_frame(a->out, frame.colour, frame.K, frame.X_world_camera);
      if (!a->depth.empty()) render::write_depth_frame(a->depth, frame.depth, frame.K_depth, frame.X_world_camera);
    } catch (const std::exception& e) {
      return fail(e.what());
    }
    return kExitOk;
  };
}

ERSA_REGISTER_COMMAND(30, add_snapshot);

}  // namespace ersa::cli
