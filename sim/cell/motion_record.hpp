// The motion of a run, recorded for replay and analysis (docs/formats/motion.md): the arm's joint
// trajectory, the gripper's opening and every object's pose, sampled at a stated rate of
// simulated time. Written by `ersa run --motion` (cell/motion_recorder.hpp), read by `ersa
// replay` and by anyone's own analysis (one JSON object per line). No Bullet here: the reader is
// fuzzed on its own (tests/fuzz).
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "ersa/expected.hpp"

namespace ersa::cell {

struct RecordedObject {
  int id = -1;
  int class_index = -1;  // index into the header's classes (the scenario's object_classes)
  Eigen::Isometry3d X_world_object = Eigen::Isometry3d::Identity();
};

struct MotionFrame {
  double t = 0.0;              // s of simulated time
  Eigen::Matrix<double, 7, 1> q = Eigen::Matrix<double, 7, 1>::Zero();  // rad, arm joints in the header's order
  double finger = 0.0;         // m, each finger's joint (0 = closed); the two are geared equal
  std::vector<RecordedObject> objects;
};

struct MotionRecording {
  double rate_hz = 0.0;
  std::vector<std::string> joints;   // arm joint names, as the robot model orders them
  std::vector<std::string> classes;  // object class names
  std::vector<MotionFrame> frames;   // strictly increasing t
  // The last frame at or before t (the first when t is before it); frames must not be empty.
  const MotionFrame& at(double t) const;
  double duration() const { return frames.empty() ? 0.0 : frames.back().t; }
};

constexpr int kMotionFormatVersion = 1;
// Limits of what a file may ask for (bad input, not a run: a run at 100 Hz for an hour is 360k).
constexpr std::size_t kMaxMotionFrames = 2'000'000;
constexpr std::size_t kMaxRecordedObjects = 1000;

// Reads and checks a recording; errors name the file, the line and the field.
Expected<MotionRecording> read_motion_file(const std::string& path);
Expected<MotionRecording> parse_motion(const std::string& text, const std::string& source);

}  // namespace ersa::cell
