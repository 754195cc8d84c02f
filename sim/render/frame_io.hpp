// Writing frames: colour PNG, depth as 16-bit PNG in millimetres (as RealSense tools write it),
// and a JSON sidecar with intrinsics and camera pose next to each image.
#pragma once

#include "render/camera.hpp"

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include <string>

namespace ersa::render {

// Sidecar path for an image: "dir/frame.png" -> "dir/frame.json".
std::string sidecar_path(const std::string& image_path);

// {"format": "ersa-camera-frame", "version": 1, "kind", "width", "height", "fx", "fy", "cx", "cy",
//  "near", "far", "convention", "X_world_camera": {"position": [x,y,z],
//  "quaternion_wxyz": [w,x,y,z]}, plus "depth_unit_m": 0.001 for depth}.
nlohmann::json camera_json(const CameraIntrinsics& K, const Eigen::Isometry3d& X_world_camera,
                           const std::string& kind);
// Parses camera_json() output back (for tools and tests). Throws with the field name on error.
void parse_camera_json(const nlohmann::json& j, CameraIntrinsics& K, Eigen::Isometry3d& X_world_camera);

// Depth metres (CV_32FC1, 0 invalid) <-> millimetres (CV_16UC1, rounded, 0 invalid; beyond
// 65.535 m also 0).
cv::Mat depth_to_mm(const cv::Mat& depth_m);
cv::Mat depth_from_mm(const cv::Mat& depth_mm);

// Each writes the image and its sidecar; throws std::runtime_error naming the path on failure.
void write_colour_frame(const std::string& png_path, const cv::Mat& bgr, const CameraIntrinsics& K,
                        const Eigen::Isometry3d& X_world_camera);
void write_depth_frame(const std::string& png_path, const cv::Mat& depth_m, const CameraIntrinsics& K,
                       const Eigen::Isometry3d& X_world_camera);

// An 8-bit preview of a depth image for people: near = white, far = dark, invalid = black.
cv::Mat depth_preview(const cv::Mat& depth_m, double near_m, double far_m);

// Plain image writing (no sidecar), creating parent directories.
void write_png(const std::string& path, const cv::Mat& image);

}  // namespace ersa::render
