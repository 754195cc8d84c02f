// ersa::PerceptionPort over any source of RGB-D frames (the simulated wrist camera, a recording).
#pragma once

#include "ersa/ports.hpp"
#include "perception/detector.hpp"

#include <functional>
#include <utility>

namespace ersa::perception {

class FramePerception : public ersa::PerceptionPort {
 public:
  using Capture = std::function<RgbdFrame()>;
  FramePerception(Capture capture, ObjectDatabase db, DetectorConfig config = {})
      : capture_(std::move(capture)), db_(std::move(db)), config_(config) {}

  ersa::PerceptionResult perceive() override { return detect_objects(capture_(), db_, config_); }

 private:
  Capture capture_;
  ObjectDatabase db_;
  DetectorConfig config_;
};

}  // namespace ersa::perception
