// A PerceptionPort that reads the physics ground truth instead of images: every object resting
// upright on the table (not held) whose centre projects into the wrist camera's image with a margin
// is reported with its exact pose (yaw folded by the class's symmetry). For unit tests and the
// explicit `ersa run --perception ground_truth`; never the default (the study's perception is the
// wrist camera plus the detector).
#pragma once

#include <string>

#include "ersa/ports.hpp"

namespace world {
class World;
}

namespace study {

struct GroundTruthPerceptionConfig {
  std::string camera_link = "wrist_camera_optical";  // URDF frame, optical convention
  int width = 640, height = 480;                     // D435 colour stream
  double fx = 382.6, fy = 382.6, cx = 319.0, cy = 246.3;
  double border_margin_px = 20.0;  // centre this close to the border: cut, not reported
  double max_height_above_rest = 0.01;  // m: higher objects are lifted, not on the table
  double max_tilt = 0.35;               // rad: fallen objects are not recognised
};

class GroundTruthPerception : public ersa::PerceptionPort {
 public:
  explicit GroundTruthPerception(const world::World& world, GroundTruthPerceptionConfig config = {});
  ersa::PerceptionResult perceive() override;

 private:
  const world::World& world_;
  GroundTruthPerceptionConfig cfg_;
};

}  // namespace study
