// Writes a World's motion as it runs (format: cell/motion_record.hpp, docs/formats/motion.md).
#pragma once

#include <fstream>
#include <string>

#include "cell/motion_record.hpp"
#include "world/world.hpp"

namespace ersa::cell {

// Samples a World at rate_hz (the first sample at the first call) into a JSONL file. `sample`
// is meant for a per-physics-step hook: it does nothing until the next sample is due.
class MotionRecorder {
 public:
  // Throws std::runtime_error naming the file when it cannot be opened.
  MotionRecorder(const std::string& path, const world::World& world, double rate_hz);
  void sample(const world::World& world);
  // Flushes and closes; false (with error()) when a write failed, e.g. a full disk.
  bool close();
  int frames() const { return frames_; }
  double rate_hz() const { return rate_hz_; }
  const std::string& error() const { return error_; }

 private:
  std::ofstream out_;
  std::string path_, error_;
  double rate_hz_ = 0.0, next_t_ = 0.0;
  int frames_ = 0;
  bool started_ = false;
};

}  // namespace ersa::cell
