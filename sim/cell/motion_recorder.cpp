#include "cell/motion_recorder.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace ersa::cell {
namespace {

using nlohmann::json;

double r6(double v) { return std::round(v * 1e6) / 1e6 + 0.0; }  // + 0.0: no "-0.0" in the file

std::vector<std::string> arm_joint_names(const world::World& w) {
  std::vector<std::string> names;
  for (int j : w.robot_model().arm_joints()) names.push_back(w.robot_model().joints()[std::size_t(j)].name);
  return names;
}

}  // namespace

MotionRecorder::MotionRecorder(const std::string& path, const world::World& world, double rate_hz)
    : out_(path, std::ios::trunc), path_(path), rate_hz_(rate_hz) {
  if (!(rate_hz > 0.0 && rate_hz <= 1000.0)) throw std::runtime_error("motion rate must be in (0, 1000] Hz, got " + std::to_string(rate_hz));
  if (!out_) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  json classes = json::array();
  for (const auto& c : world.cell().object_classes) classes.push_back(c.name);
  out_ << json{{"type", "header"}, {"format", "ersa-motion"}, {"version", kMotionFormatVersion}, {"rate_hz", rate_hz},
               {"joints", arm_joint_names(world)}, {"classes", classes}}
              .dump()
       << "\n";
}

void MotionRecorder::sample(const world::World& w) {
  if (started_ && w.time() + 1e-9 < next_t_) return;
  if (!started_) next_t_ = w.time();
  started_ = true;
  while (next_t_ <= w.time() + 1e-9) next_t_ += 1.0 / rate_hz_;
  json q = json::array();
  for (int i = 0; i < 7; ++i) q.push_back(r6(w.q()[i]));
  json objects = json::array();
  w.for_each_object_pose([&](int id, int class_index, const Eigen::Isometry3d& X) {
    const Eigen::Quaterniond r(X.linear());
    const Eigen::Vector3d& p = X.translation();
    objects.push_back(json::array({id, class_index, r6(p.x()), r6(p.y()), r6(p.z()), r6(r.x()), r6(r.y()), r6(r.z()), r6(r.w())}));
  });
  out_ << json{{"t", r6(w.time())}, {"q", q}, {"finger", r6(0.5 * w.finger_opening())}, {"objects", objects}}.dump() << "\n";
  ++frames_;
}

bool MotionRecorder::close() {
  if (!out_.is_open()) return error_.empty();
  out_.flush();
  const bool ok = bool(out_);
  out_.close();
  if (!ok || out_.fail()) error_ = "cannot write " + path_ + " (disk full?)";
  return error_.empty();
}

}  // namespace ersa::cell
