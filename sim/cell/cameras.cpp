#include "cell/cameras.hpp"

#include <cmath>
#include <stdexcept>

namespace ersa::cell {
namespace {

// The D435 depth intrinsics at a colour resolution: the measured preset when there is one, else
// the 640x480 preset scaled (same FOV).
render::CameraIntrinsics d435_depth_for(int width, int height) {
  if (width == 640 && height == 480) return render::d435_depth_640x480();
  if (width == 1280 && height == 720) return render::d435_depth_1280x720();
  render::CameraIntrinsics K = render::d435_depth_640x480();
  const double sx = width / 640.0, sy = height / 480.0;
  K.fx *= sx;
  K.fy *= sy;
  K.cx = (K.cx + 0.5) * sx - 0.5;
  K.cy = (K.cy + 0.5) * sy - 0.5;
  K.width = width;
  K.height = height;
  return K;
}

}  // namespace

CellCamera default_wrist_camera(const robot::RobotModel& model) {
  CellCamera c;
  c.name = "wrist";
  c.K = render::d435_colour_640x480();
  c.K_depth = render::d435_depth_640x480();
  c.d435_depth = true;
  c.link = model.camera_link();  // wrist_camera_optical: the optical frame itself
  return c;
}

CellCamera default_study_camera(const world::CellConfig& s) {
  // From the operator's side (+x) and a little to their left, elevated, looking down at the cell:
  // robot, rectangle, container and crosses all in view (as in the paper's Fig. 1 photo).
  CellCamera c;
  c.name = "study";
  c.K = render::intrinsics_from_hfov(1024, 768, 52.0 * M_PI / 180.0);
  c.K_depth = c.K;
  const double tx = s.table.center[0], ty = s.table.center[1];
  const Eigen::Vector3d target(tx - 0.10, ty, 0.18);
  const Eigen::Vector3d eye(tx + 1.70, ty - 0.30, 1.30);
  c.X_world_camera = render::look_at(eye, target, Eigen::Vector3d::UnitZ());
  return c;
}

CellCamera default_top_camera(const world::CellConfig& s) {
  // Straight down over the table's centre; image up = towards the robot (-x), so the image is
  // seen as the operator sees the table: their right (+y) is the image's right.
  CellCamera c;
  c.name = "top";
  c.K = render::intrinsics_from_hfov(640, 480, 48.0 * M_PI / 180.0);
  c.K_depth = c.K;
  const Eigen::Vector3d target(s.table.center[0], s.table.center[1], 0.0);
  c.X_world_camera = render::look_at(target + Eigen::Vector3d(0, 0, 1.8), target, -Eigen::Vector3d::UnitX());
  return c;
}

std::vector<CellCamera> cell_cameras(const world::CellConfig& s, const robot::RobotModel& model) {
  std::vector<CellCamera> cams{default_wrist_camera(model), default_study_camera(s), default_top_camera(s)};
  for (const auto& cfg : s.cameras) {
    CellCamera c;
    c.name = cfg.name;
    c.K.width = cfg.width;
    c.K.height = cfg.height;
    c.K.fx = cfg.fx;
    c.K.fy = cfg.fy;
    c.K.cx = cfg.cx;
    c.K.cy = cfg.cy;
    c.K_depth = c.K;
    if (cfg.name == "wrist") {
      c.K_depth = d435_depth_for(cfg.width, cfg.height);
      c.d435_depth = true;
    }
    if (cfg.pose) {
      c.X_world_camera = world::pose_of(*cfg.pose);
    } else {
      c.link = model.link_index(cfg.mount->link);
      if (c.link < 0)
        throw std::runtime_error("camera '" + cfg.name + "': mount link '" + cfg.mount->link + "' is not a link of the robot");
      c.X_link_camera = world::pose_of(cfg.mount->pose);
    }
    bool replaced = false;
    for (auto& existing : cams)
      if (existing.name == c.name) {
        existing = c;
        replaced = true;
      }
    if (!replaced) cams.push_back(c);
  }
  return cams;
}

const CellCamera* find_camera(const std::vector<CellCamera>& cameras, const std::string& name) {
  for (const auto& c : cameras)
    if (c.name == name) return &c;
  return nullptr;
}

std::string camera_names(const std::vector<CellCamera>& cameras) {
  std::string out;
  for (const auto& c : cameras) out += (out.empty() ? "" : ", ") + c.name;
  return out;
}

Eigen::Isometry3d camera_pose(const CellCamera& camera, const WorldScene& scene) {
  if (camera.link < 0) return camera.X_world_camera;
  return scene.X_world_links().at(std::size_t(camera.link)) * camera.X_link_camera;
}

void render_camera(render::Renderer& renderer, const WorldScene& scene, const CellCamera& camera, bool with_depth,
                   std::uint64_t seed, CameraFrame& frame) {
  frame.K = camera.K;
  frame.K_depth = camera.K_depth;
  frame.X_world_camera = camera_pose(camera, scene);
  renderer.render_colour(scene.scene(), camera.K, frame.X_world_camera, frame.colour);
  if (!with_depth) {
    frame.depth.release();
    return;
  }
  renderer.render_depth(scene.scene(), camera.K_depth, frame.X_world_camera, frame.depth);
  if (camera.d435_depth) render::apply_d435_depth_model(frame.depth, camera.K_depth.fx, seed, camera.depth_model, frame.depth);
}

}  // namespace ersa::cell
