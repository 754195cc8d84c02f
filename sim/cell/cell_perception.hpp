// The engine's PerceptionPort for the simulated cell: render the wrist RGB-D frame of the world's
// current state, run the detector with the scenario's object classes, report in the world frame.
#pragma once

#include <cstdint>
#include <memory>

#include "cell/cameras.hpp"
#include "cell/motion_record.hpp"
#include "cell/world_scene.hpp"
#include "ersa/ports.hpp"
#include "perception/detector.hpp"
#include "perception/object_db.hpp"
#include "render/renderer.hpp"
#include "world/world.hpp"

namespace ersa::cell {

// The detector's classes from the scenario's object classes (shape, size, colour, symmetry).
perception::ObjectDatabase object_database(const world::CellConfig& scenario);

// The detector's view of a rendered cell frame: colour and depth both from the camera's optical
// frame (the cell renders the two passes from one pose). Shares the images, copies nothing.
perception::RgbdFrame rgbd_frame(const CameraFrame& frame);

struct CellPerceptionConfig {
  std::string camera = "wrist";       // which of cell_cameras() takes the frames
  std::uint64_t seed = 0;             // depth noise of frame k is drawn from seed + k (set per session)
  perception::DetectorConfig detector;

  template <class V>
  void describe(V& v) {
    v("camera", camera, {.doc = "which camera takes the frames the programmer and interpreter perceive"});
    v("detector", detector, {.doc = "the OpenCV detector"});
  }
};

class CellPerception : public ersa::PerceptionPort {
 public:
  // Keeps a reference to the world (which must outlive this). `renderer` may be shared with other
  // users in the same thread; null: one is created.
  CellPerception(const world::World& world, CellPerceptionConfig config = {},
                 std::shared_ptr<render::Renderer> renderer = nullptr);

  ersa::PerceptionResult perceive() override;

  // A session's programmer takes the robot's pose from the last joint-state sample (joint angles q,
  // gripper opening in m), not from the simulated arm: the live arm may have moved a step or two
  // since, and a replayed arm lags the log under its controller (most under a held object). Until
  // clear_robot_pose(), frames draw the robot, and so the wrist camera, at that sample (the objects
  // as they are), so a session and the replay of its log perceive from the same camera pose.
  void set_robot_pose(const robot::Vector7d& q, double gripper_opening);
  void clear_robot_pose() { sampled_robot_ = false; }

  const CameraFrame& last_frame() const { return frame_; }  // what the last perceive() saw
  const perception::ObjectDatabase& database() const { return db_; }
  const CellCamera& camera() const { return camera_; }
  std::uint64_t frame_count() const { return frames_; }

 private:
  const world::World& world_;
  CellPerceptionConfig config_;
  std::shared_ptr<render::Renderer> renderer_;
  WorldScene scene_;
  CellCamera camera_;
  perception::ObjectDatabase db_;
  CameraFrame frame_;
  std::uint64_t frames_ = 0;
  bool sampled_robot_ = false;
  MotionFrame sample_;  // the robot of set_robot_pose(); objects filled per frame
};

}  // namespace ersa::cell
