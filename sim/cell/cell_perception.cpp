#include "cell/cell_perception.hpp"

#include <stdexcept>

#include "ersa/stage_clock.hpp"

namespace ersa::cell {

perception::ObjectDatabase object_database(const world::CellConfig& s) {
  perception::ObjectDatabase db;
  for (const auto& oc : s.object_classes) db.classes.push_back(oc);  // the description, without the role
  return db;
}

namespace {
CellCamera pick_camera(const world::World& w, const std::string& name) {
  const auto cams = cell_cameras(w.cell(), w.robot_model());
  const CellCamera* c = find_camera(cams, name);
  if (!c) throw std::runtime_error("perception camera '" + name + "' is not one of: " + camera_names(cams));
  return *c;
}
}  // namespace

CellPerception::CellPerception(const world::World& world, CellPerceptionConfig config,
                               std::shared_ptr<render::Renderer> renderer)
    : world_(world),
      config_(std::move(config)),
      renderer_(renderer ? std::move(renderer) : std::make_shared<render::Renderer>()),
      scene_(world),
      camera_(pick_camera(world, config_.camera)),
      db_(object_database(world.cell())) {
  config_.detector.table_z = 0.0;  // the world's table top
  config_.detector.depth_min_range = camera_.depth_model.min_range_m;
}

perception::RgbdFrame rgbd_frame(const CameraFrame& frame) {
  perception::RgbdFrame f;
  f.colour = frame.colour;
  f.K_colour = frame.K;
  f.X_world_colour = frame.X_world_camera;
  f.depth = frame.depth;
  f.K_depth = frame.K_depth;
  f.X_world_depth = frame.X_world_camera;
  return f;
}

void CellPerception::set_robot_pose(const robot::Vector7d& q, double gripper_opening) {
  sample_.q = q;
  sample_.finger = 0.5 * gripper_opening;  // each finger's joint, as WorldScene draws the world's
  sampled_robot_ = true;
}

ersa::PerceptionResult CellPerception::perceive() {
  {
    ersa::stage::Scope stage(ersa::stage::Stage::Render);
    if (sampled_robot_) {
      sample_.objects.clear();
      world_.for_each_object_pose([this](int id, int class_index, const Eigen::Isometry3d& X) {
        sample_.objects.push_back({id, class_index, X});
      });
      scene_.update(world_, sample_);
    } else {
      scene_.update(world_);
    }
    render_camera(*renderer_, scene_, camera_, /*with_depth=*/true, config_.seed + frames_, frame_);
  }
  ++frames_;
  ersa::stage::Scope stage(ersa::stage::Stage::Perception);
  ersa::PerceptionResult r = perception::detect_objects(rgbd_frame(frame_), db_, config_.detector);
  r.X_world_camera = frame_.X_world_camera;
  return r;
}

}  // namespace ersa::cell
