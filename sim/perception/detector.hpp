// Detection of known objects standing upright on the table in a wrist RGB-D frame.
//
// 1. Segment each class in the colour image by hue (HSV window around the class colour).
// 2. Per connected blob: reject it if it touches the image border (cut objects never get a pose).
// 3. Initial position: the blob centre's ray intersected with the plane half-way up the object,
//    then, when the top face is beyond the depth camera's minimum range, the centroid of the
//    blob's top-face depth points (the depth frame is registered into the colour image through
//    both cameras' poses and intrinsics); their height is checked against the class.
// 4. Refinement: (x, y, yaw) on the table so that the model's projected outline (convex hull of
//    the projected box corners / cylinder rims) best overlaps the blob's outline (IoU of convex
//    polygons, Nelder-Mead, several yaw starts). Yaw is folded by the class's symmetry.
// 5. Confidence: the outline IoU, times agreement of the measured top height with the class.
#pragma once

#include "ersa/detection.hpp"
#include "perception/object_db.hpp"
#include "render/camera.hpp"

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <vector>

namespace ersa::perception {

struct RgbdFrame {
  cv::Mat colour;  // CV_8UC3 BGR
  render::CameraIntrinsics K_colour;
  Eigen::Isometry3d X_world_colour = Eigen::Isometry3d::Identity();  // optical convention
  cv::Mat depth;   // CV_32FC1 metres along optical z, 0 invalid; may be empty
  render::CameraIntrinsics K_depth;
  Eigen::Isometry3d X_world_depth = Eigen::Isometry3d::Identity();
};

struct DetectorConfig {
  double table_z = 0.0;             // table top height in the world
  double hue_tolerance_deg = 20.0;  // half-width of the hue window around the class colour
  double min_saturation = 0.45;     // 0..1: rejects table, black markers, grey robot
  double min_value = 0.12;          // 0..1: rejects shadows and black
  int min_blob_pixels = 150;        // smaller blobs are ignored (far away or noise)
  int border_margin_px = 2;         // a blob this close to the border is cut: rejected
  double min_iou = 0.80;            // outline fit below this: rejected (e.g. two touching objects)
  double max_height_error = 0.015;  // m; measured top height vs class height, when depth is valid
  double depth_min_range = 0.11;    // m, the depth camera's minimum range (D435)
  double depth_range_margin = 0.01; // top faces closer than min range + this: depth not used
  bool report_partial = false;      // true: cut objects are reported with partial = true (pose unreliable)
};

// Detections in the world frame. X_world_object: origin at the object's centre (half its height
// above the table), z up, yaw about world z folded into [-symmetry/2, symmetry/2) (0 for full symmetry).
ersa::PerceptionResult detect_objects(const RgbdFrame& frame, const ObjectDatabase& db, const DetectorConfig& config = {});

}  // namespace ersa::perception
