// The cell's cameras: the eye-in-hand D435 ("wrist"), a fixed "study" camera that shows the cell
// from the operator's side like the paper's Fig. 1 photo, and a "top" camera straight down over
// the table. Scenario `cameras` entries replace a built-in camera of the same name or add one.
// Conventions, defaults and how to override them: docs/cameras.md.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "cell/world_scene.hpp"
#include "render/camera.hpp"
#include "render/depth_model.hpp"
#include "render/renderer.hpp"
#include "robot/robot_model.hpp"
#include "world/scenario.hpp"

namespace ersa::cell {

struct CellCamera {
  std::string name;
  render::CameraIntrinsics K;        // colour pass
  render::CameraIntrinsics K_depth;  // depth pass (same optical frame; the wrist uses the D435 depth intrinsics)
  bool d435_depth = false;           // apply the D435 range limits and RMS noise to depth frames
  render::D435DepthModel depth_model;
  int link = -1;                     // >= 0: mounted on this robot link, pose X_link_camera
  Eigen::Isometry3d X_link_camera = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_world_camera = Eigen::Isometry3d::Identity();  // when fixed (link < 0)
};

// The three built-in cameras for this scenario and robot, in the order wrist, study, top.
CellCamera default_wrist_camera(const robot::RobotModel& model);
CellCamera default_study_camera(const world::CellConfig& scenario);
CellCamera default_top_camera(const world::CellConfig& scenario);

// Built-ins, then the scenario's entries (same name: replaces; new name: appended). Throws
// std::runtime_error naming the camera when its mount link is not a link of the robot.
std::vector<CellCamera> cell_cameras(const world::CellConfig& scenario, const robot::RobotModel& model);
const CellCamera* find_camera(const std::vector<CellCamera>& cameras, const std::string& name);
std::string camera_names(const std::vector<CellCamera>& cameras);  // "wrist, study, top"

// Optical-frame pose of the camera for the scene's current link poses.
Eigen::Isometry3d camera_pose(const CellCamera& camera, const WorldScene& scene);

struct CameraFrame {
  cv::Mat colour;  // CV_8UC3 BGR
  cv::Mat depth;   // CV_32FC1 metres along optical z, 0 invalid (empty when not rendered)
  render::CameraIntrinsics K, K_depth;
  Eigen::Isometry3d X_world_camera = Eigen::Isometry3d::Identity();
};

// Renders colour (and depth when `with_depth`) of the scene as it is now. Depth of a camera with
// d435_depth gets the D435 model with `seed`; others get the ideal depth. Images in `frame` are
// reused when their size fits.
void render_camera(render::Renderer& renderer, const WorldScene& scene, const CellCamera& camera, bool with_depth,
                   std::uint64_t seed, CameraFrame& frame);

}  // namespace ersa::cell
