// A kinematic stand-in for the study cell (unit tests only): the TCP reaches every target
// exactly, a closed gripper carries whatever object sits between its pads, a released object
// drops upright onto the table, and perception reports true poses of what the camera can see.
// The Bullet cell (sim/world) replaces all of this in the real runs.
#pragma once

#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "ersa/ports.hpp"

namespace ersa::testing {

struct KinematicObject {
  int id = 0;
  std::string object_class;  // "dip" or "place"
  double half_height = 0.02;
  Eigen::Isometry3d X_world_object = Eigen::Isometry3d::Identity();  // at the object's centre
  bool attached = false;
  Eigen::Isometry3d X_tcp_object = Eigen::Isometry3d::Identity();
  // Bookkeeping for the checks.
  Eigen::Isometry3d X_world_pickup = Eigen::Isometry3d::Identity();
  bool dipped = false;
  bool grasped_once = false;
  bool removed = false;
  std::optional<Eigen::Isometry3d> X_world_final;
};

struct KinematicCellLayout {
  Eigen::Vector2d container_centre{0.35, 0.40};
  double container_half_inner = 0.07;
  double rim_z = 0.10;
  double dip_depth = 0.03;
  Eigen::Isometry3d X_tcp_camera = Eigen::Isometry3d::Identity();
  double camera_half_fov = 35.0 * M_PI / 180.0;
  double camera_min_range = 0.11;
};

class KinematicCell : public RobotPort, public PerceptionPort {
 public:
  KinematicCell(KinematicCellLayout layout, Pose start);

  // Objects already in the cell (e.g. cubes on occupied crosses).
  void add_static_object(const std::string& cls, double half_height, const Eigen::Vector3d& centre);
  // Arrivals: each appears in the rectangle when it is empty and the previous one is dealt with.
  void schedule_arrival(const std::string& cls, double half_height, const Eigen::Vector3d& centre, double yaw);

  Pose current_pose() const override { return pose_; }
  MoveOutcome move_to(const Pose& target) override;
  double now() const override { return t_; }
  void wait(double seconds) override;
  PerceptionResult perceive() override;

  const std::vector<KinematicObject>& objects() const { return objects_; }
  bool schedule_done() const { return pending_.empty() && !arrival_in_rectangle(); }

 private:
  void update_arrivals();
  bool arrival_in_rectangle() const;
  void set_tool(ToolState tool);

  KinematicCellLayout layout_;
  Pose pose_;
  double t_ = 0.0;
  std::vector<KinematicObject> objects_;
  struct Pending {
    std::string cls;
    double half_height;
    Eigen::Isometry3d X;
  };
  std::deque<Pending> pending_;
  int current_arrival_ = -1;
};

}  // namespace ersa::testing
