// Small helpers to write Programs in tests.
#pragma once

#include "ersa/program.hpp"

namespace ersa::testing {

inline Eigen::Matrix3d R_down() {  // TCP z pointing down (rotation by pi about world x)
  return Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
}

inline Pose pose_at(double x, double y, double z, ToolState tool = ToolState::Open,
                    const Eigen::Matrix3d& R = R_down()) {
  Pose p;
  p.X_world_tcp.setIdentity();
  p.X_world_tcp.linear() = R;
  p.X_world_tcp.translation() = Eigen::Vector3d(x, y, z);
  p.tool = tool;
  return p;
}

inline Pose offset(double x, double y, double z, ToolState tool = ToolState::Open) {
  return pose_at(x, y, z, tool, Eigen::Matrix3d::Identity());
}

class SpecBuilder {
 public:
  StateId state(const std::string& name) {
    spec_.states.push_back({name, std::nullopt});
    return static_cast<StateId>(spec_.states.size() - 1);
  }
  int input(const std::string& name, std::vector<ObjectCondition> conds) {
    spec_.inputs.push_back({name, std::move(conds)});
    return static_cast<int>(spec_.inputs.size() - 1);
  }
  SpecBuilder& add(StateId from, StateId to, Input in, Update u) {
    spec_.transitions.push_back({from, to, in, u, {}, {}});
    return *this;
  }
  SpecBuilder& variables(int n) { spec_.variables = n; return *this; }
  SpecBuilder& initial(StateId q) { spec_.initial_state = q; return *this; }
  Program build() const { return Program(spec_); }
  ProgramSpec& spec() { return spec_; }

 private:
  ProgramSpec spec_;
};

inline ObjectCondition box_condition(const std::string& cls, Eigen::Vector3d lo, Eigen::Vector3d hi) {
  ObjectCondition c;
  c.object_class = cls;
  c.region = WorldBoxRegion{lo, hi};
  return c;
}

}  // namespace ersa::testing
