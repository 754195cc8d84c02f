#include "robot/robot_data.hpp"

#include <random>

namespace ersa::robot {

namespace {
// Weights of the LMA error (translation in m, rotation in rad): 0.2 m of lever per radian.
Eigen::Matrix<double, 6, 1> lma_weights() {
  Eigen::Matrix<double, 6, 1> L;
  L << 1.0, 1.0, 1.0, 0.2, 0.2, 0.2;
  return L;
}

int segments_to(const KDL::Chain& chain, const std::string& link) {
  for (unsigned i = 0; i < chain.getNrOfSegments(); ++i)
    if (chain.getSegment(i).getName() == link) return static_cast<int>(i) + 1;
  return static_cast<int>(chain.getNrOfSegments());
}
}  // namespace

RobotData::RobotData(const RobotModel& model)
    : chain(model.chain_ptr()),
      fk(*chain),
      jacobian(*chain),
      dynamics(*chain, KDL::Vector(0.0, 0.0, -9.81)),
      lma(*chain, lma_weights(), 1e-12, 300, 1e-15),
      flange_segment(segments_to(*chain, model.links()[model.flange_link()].name)),
      q(7), qd(7), tau(7), q_out(7), J(7), M(7),
      X_base_link(model.links().size(), Eigen::Isometry3d::Identity()) {
  // Restart seeds: a fixed pseudo-random set inside 80 % of the joint range. Bits are taken
  // directly from mt19937_64 so the set is the same with every standard library.
  std::mt19937_64 rng(0x4c575234u);
  const Vector7d mid = 0.5 * (model.q_lower() + model.q_upper());
  const Vector7d half = 0.4 * (model.q_upper() - model.q_lower());
  for (int s = 0; s < 32; ++s) {
    Vector7d seed;
    for (int k = 0; k < 7; ++k) {
      const double u = static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);  // [0, 1)
      seed[k] = mid[k] + (2.0 * u - 1.0) * half[k];
    }
    ik_seeds.push_back(seed);
  }
}

}  // namespace ersa::robot
