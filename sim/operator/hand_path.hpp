// A human hand path for the virtual operator (docs/operator.md): what the hand wants the TCP to
// do over time. Segments are appended in time order: holds, minimum-jerk reaches, and the haptic
// gestures (pin down/up, twist, circle) shaped like a person makes them, plus physiological
// tremor (a seeded sum of sinusoids at 8-12 Hz). The hand (hand.hpp) turns it into a wrench.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <vector>

namespace ersa::op {

// The hand's goal for the TCP: position, heading of the gripper about world z (gripper pointing
// down) and a twist about the TCP z axis on top (positive: right-handed about the approach axis,
// i.e. clockwise seen from above with the gripper down, as the recognizer's twist_cw).
struct HandTarget {
  Eigen::Vector3d p_world_tcp = Eigen::Vector3d::Zero();
  double yaw = 0.0;
  double twist = 0.0;
  // A nod (the point gesture): the tool axis tilted by `tilt` about the TCP, towards the world
  // heading tilt_heading. 0 leaves the orientation exactly as without it.
  double tilt = 0.0;
  double tilt_heading = 0.0;
  Eigen::Matrix3d R_world_tcp() const;
};

struct TremorConfig {
  double rms_m = 0.0002;       // per-axis RMS of the hand's positional tremor
  double rot_rms_rad = 0.0005; // rotational tremor (twist channel)
  double f_min_hz = 8.0, f_max_hz = 12.0;
};

// Minimum-jerk progress s(u) for u in [0, 1] (Flash & Hogan): peak speed 1.875 x mean.
double min_jerk(double u);

class HandPath {
 public:
  HandPath(const HandTarget& start, double t0, const TremorConfig& tremor, std::uint64_t seed);

  double end_time() const { return t_end_; }
  const HandTarget& end_target() const { return end_; }

  void hold(double duration);
  // Minimum-jerk reach to p (and heading yaw) in `duration`.
  void reach(const Eigen::Vector3d& p, double yaw, double duration);
  // Duration of a reach of distance d with the given peak speed (min-jerk: v_peak = 1.875 d / T).
  static double reach_duration(double distance, double peak_speed, double min_duration = 0.4);
  // Vertical excursion and back: depth > 0 goes down first (pin down), < 0 up first (pin up).
  // `lateral` is the horizontal bulge at the turning point; `end_offset` where the hand ends.
  void pin(double depth, double t_out, double dwell, double t_back, const Eigen::Vector3d& lateral,
           const Eigen::Vector3d& end_offset);
  // Last-joint twist of `angle` (signed) and back; return_error * angle is left over.
  void twist(double angle, double t_out, double dwell, double t_back, double return_error);
  // Tool-axis tilt of `angle` towards `heading` and back about the TCP (the point gesture's nod);
  // return_error * angle is left over.
  void nod(double angle, double heading, double t_out, double dwell, double t_back, double return_error);
  // `count` vertical excursions of `depth` (> 0 down: tap twice; < 0 up: lift twice) in one
  // motion of `duration`, back to the start between them without a rest.
  void pins(double depth, int count, double duration, const Eigen::Vector3d& lateral);
  // The last joint turned back and forth: `lobes` half-waves of `angle` on alternating sides,
  // starting towards the sign of `angle`, in `duration`, ending where it started.
  void wiggle(double angle, int lobes, double duration);
  // A horizontal circle through the current position about `center` (xy), `turns` turns in
  // `duration` (minimum-jerk progress), ccw when direction > 0, ellipse aspect on the y axis.
  void circle(const Eigen::Vector3d& center, double turns, double duration, int direction, double aspect);

  // The nominal target plus tremor at time t.
  HandTarget at(double t) const;
  HandTarget nominal(double t) const;

 private:
  enum class Kind { Hold, Reach, Pin, Twist, Circle, Nod, Pins, Wiggle };
  struct Segment {
    Kind kind;
    double t0, t1;
    HandTarget start, goal;      // goal: end of a reach
    double a = 0, t_out = 0, dwell = 0, t_back = 0, ret = 0;  // pin depth / twist angle and timing
    Eigen::Vector3d lateral = Eigen::Vector3d::Zero(), end_offset = Eigen::Vector3d::Zero();
    Eigen::Vector3d center = Eigen::Vector3d::Zero();
    double r = 0, phi0 = 0, turns = 1, aspect = 1;
    int dir = 1;
    int count = 1;        // pins: excursions; wiggle: lobes
    double heading = 0;   // nod
  };
  HandTarget eval(const Segment& s, double t) const;
  void push(Segment s);

  std::vector<Segment> segs_;
  mutable std::size_t cursor_ = 0;
  HandTarget start_, end_;
  double t0_, t_end_;
  struct Sine {
    double a, f, phase;
  };
  std::array<std::array<Sine, 5>, 4> tremor_{};  // x, y, z, twist
};

}  // namespace ersa::op
