// What the study sees through the cell's cameras: the wrist-camera perception the runs use by default, study-camera
// keyframes, and the cross-check of the top camera's final frame against ground truth.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>

#include "cell/cell_perception.hpp"
#include "study/cell_run.hpp"
#include "study/task_checker.hpp"

namespace study {

// CellPerception (wrist D435 + detector) with depth noise seeded by `seed`.
PerceptionFactory wrist_camera_perception_factory(std::uint64_t seed, ersa::cell::CellPerceptionConfig config = {});

// Renders one camera of the cell to PNG files (reuses its renderer and scene).
class CameraRecorder {
 public:
  CameraRecorder(const world::World& world, const std::string& camera = "study");
  ~CameraRecorder();
  void write_png(const world::World& world, const std::string& path);
  // The colour frame (BGR) of the world as it is now; valid until the next call.
  const cv::Mat& render(const world::World& world);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct ImageCheckConfig {
  double position_tolerance = 0.015;  // m (xy) between a detection and a ground-truth object
  bool hide_robot = true;             // render the final frame without the arm, which can hide objects
  CheckerConfig checker;              // the task checker's definitions of resting and upright

  template <class V>
  void describe(V& v) {
    v("position_tolerance", position_tolerance, {.unit = "m", .min = 0, .doc = "xy distance between a detection and a ground-truth object that still matches"});
    v("hide_robot", hide_robot, {.doc = "render the final frame without the arm, which can hide objects"});
  }
};

// Renders the top camera at the world's current state, detects objects, and matches them with
// the ground-truth objects resting upright on the table. Returns {"available", "agree",
// "ground_truth", "detected", "matched", "missing": [...], "extra": [...]}; writes the frame
// to `png_path` when not empty.
nlohmann::json top_camera_check(const world::World& world, const std::string& png_path = "", const ImageCheckConfig& cfg = {});

}  // namespace study
