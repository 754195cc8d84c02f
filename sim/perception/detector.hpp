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
//    polygons, Nelder-Mead from the best of a few sampled yaws; several yaw starts when that fit
//    is poor). Yaw is folded by the class's symmetry.
// 5. Confidence: the outline IoU, times agreement of the measured top height with the class.
#pragma once

#include "ersa/fields.hpp"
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
  // The top face from depth: the quantile of the blob's point heights taken as the top, and the
  // band below it whose points give the top's centre (sides seen obliquely are left out).
  int min_top_points = 20;
  double top_quantile = 0.9;
  double top_band = 0.005;          // m
  // The outline fit (Nelder-Mead over x, y and, for finite symmetry, yaw): initial steps, iterations,
  // the restart from the optimum with smaller steps, and the relative simplex size that ends it.
  double fit_step_m = 0.004;
  double fit_step_rad = 0.1;
  int fit_iterations = 300;
  double fit_restart_scale = 0.25;
  int fit_restart_iterations = 200;
  double fit_tolerance = 1e-3;
  // Yaw (finite symmetry only): the outline cost at fit_yaw_samples evenly spaced yaws picks the
  // start of one fit; when its IoU is below fit_accept_iou, fits from fit_yaw_starts spread yaws
  // follow and the best wins (fit_yaw_samples = 0: always the spread starts).
  int fit_yaw_samples = 16;
  double fit_accept_iou = 0.9;
  int fit_yaw_starts = 4;
  // Points this close to the camera plane are not projected (behind or at the lens).
  double min_projection_depth = 1e-3;  // m

  template <class V>
  void describe(V& v) {
    v("table_z", table_z, {.unit = "m", .doc = "table top height in the world"});
    v("hue_tolerance_deg", hue_tolerance_deg, {.unit = "deg", .min = 0, .max = 180, .doc = "half-width of the hue window around the class colour"});
    v("min_saturation", min_saturation, {.min = 0, .max = 1, .doc = "rejects table, black markers, grey robot"});
    v("min_value", min_value, {.min = 0, .max = 1, .doc = "rejects shadows and black"});
    v("min_blob_pixels", min_blob_pixels, {.unit = "px", .min = 1, .doc = "smaller blobs are ignored"});
    v("border_margin_px", border_margin_px, {.unit = "px", .min = 0, .doc = "a blob this close to the image border is cut: rejected"});
    v("min_iou", min_iou, {.min = 0, .max = 1, .doc = "outline fit below this is rejected (e.g. two touching objects)"});
    v("max_height_error", max_height_error, {.unit = "m", .min = 0, .doc = "measured top height vs class height, when depth is valid"});
    v("depth_min_range", depth_min_range, {.unit = "m", .min = 0, .doc = "the depth camera's minimum range (D435)"});
    v("depth_range_margin", depth_range_margin, {.unit = "m", .min = 0, .doc = "top faces closer than min range + this: depth not used"});
    v("report_partial", report_partial, {.doc = "report cut objects (partial = true, pose unreliable)"});
    v("min_top_points", min_top_points, {.min = 1, .doc = "depth points a blob needs for its top face to be measured"});
    v("top_quantile", top_quantile, {.min = 0, .max = 1, .doc = "quantile of the blob's point heights taken as its top"});
    v("top_band", top_band, {.unit = "m", .min = 0, .doc = "points this far below the top give the top face's centre"});
    v("fit_step_m", fit_step_m, {.unit = "m", .min = 0, .min_open = true, .max = 0.1, .doc = "outline fit: initial step in x and y"});
    v("fit_step_rad", fit_step_rad, {.unit = "rad", .min = 0, .min_open = true, .max = 3.2, .doc = "outline fit: initial step in yaw"});
    v("fit_iterations", fit_iterations, {.min = 1, .max = 100000, .doc = "outline fit: iterations of the first run"});
    v("fit_restart_scale", fit_restart_scale, {.min = 0, .min_open = true, .max = 1, .doc = "outline fit: steps of the restart as a fraction of the first"});
    v("fit_restart_iterations", fit_restart_iterations, {.min = 0, .max = 100000, .doc = "outline fit: iterations of the restart"});
    v("fit_tolerance", fit_tolerance, {.min = 0, .min_open = true, .max = 1, .doc = "outline fit: stop when the simplex is this fraction of the initial step"});
    v("fit_yaw_samples", fit_yaw_samples, {.min = 0, .max = 1000, .doc = "outline fit: yaws sampled for the start of the first fit (0: spread starts only)"});
    v("fit_accept_iou", fit_accept_iou, {.min = 0, .max = 1, .doc = "outline fit: below this IoU the spread yaw starts are fitted too"});
    v("fit_yaw_starts", fit_yaw_starts, {.min = 1, .max = 100, .doc = "outline fit: spread yaw starts over the symmetry period"});
    v("min_projection_depth", min_projection_depth, {.unit = "m", .min = 0, .min_open = true, .doc = "points closer to the camera plane are not projected"});
  }
};

// Detections in the world frame. X_world_object: origin at the object's centre (half its height
// above the table), z up, yaw about world z folded into [-symmetry/2, symmetry/2) (0 for full symmetry).
ersa::PerceptionResult detect_objects(const RgbdFrame& frame, const ObjectDatabase& db, const DetectorConfig& config = {});

}  // namespace ersa::perception
