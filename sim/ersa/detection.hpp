// What perception reports: objects of known classes with their world poses.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace ersa {

struct Detection {
  std::string object_class;
  Eigen::Isometry3d X_world_object = Eigen::Isometry3d::Identity();
  double confidence = 1.0;
  // Rotational symmetry of the class about its vertical axis: 2*pi/N for N-fold symmetry
  // (pi/2 for a cube), 0 for full symmetry (a cylinder), 2*pi for none.
  double symmetry_angle = 2.0 * 3.14159265358979323846;
  // Cut by the image border: the pose is not trustworthy; never matched by an input.
  bool partial = false;
};

struct PerceptionResult {
  // Pose of the camera that took the frame (optical frame: z forward, x right, y down).
  Eigen::Isometry3d X_world_camera = Eigen::Isometry3d::Identity();
  std::vector<Detection> detections;
};

}  // namespace ersa
