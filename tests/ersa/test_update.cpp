#include <gtest/gtest.h>

#include "ersa/update.hpp"
#include "program_builder_support.hpp"

using namespace ersa;
using namespace ersa::testing;

TEST(Update, AbsoluteIgnoresCurrentPose) {
  PoseVariables d(1);
  const Pose target = pose_at(0.4, 0.1, 0.3, ToolState::Closed);
  auto r = apply_update(Update::absolute(target), pose_at(0.1, 0.2, 0.3), d, std::nullopt);
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->X_world_tcp.isApprox(target.X_world_tcp));
  EXPECT_EQ(r->tool, ToolState::Closed);
}

TEST(Update, RelativeComposesInTcpFrame) {
  PoseVariables d;
  const Pose p_a = pose_at(0.5, 0.0, 0.4);                  // TCP z points down
  auto r = apply_update(Update::relative(offset(0, 0, 0.1)), p_a, d, std::nullopt);
  ASSERT_TRUE(r);
  // +z in the TCP frame is down in the world.
  EXPECT_NEAR(r->X_world_tcp.translation().z(), 0.3, 1e-12);
  EXPECT_TRUE(r->X_world_tcp.isApprox(p_a.X_world_tcp * offset(0, 0, 0.1).X_world_tcp));
}

TEST(Update, RelativeToObjectUsesObjectPose) {
  PoseVariables d;
  Eigen::Isometry3d X_world_object = Eigen::Isometry3d::Identity();
  X_world_object.translation() << 0.5, 0.05, 0.02;
  X_world_object.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Pose p_bar = pose_at(0, 0, 0.1);
  auto r = apply_update(Update::relative_to_object(p_bar), pose_at(0, 0, 1), d, X_world_object);
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->X_world_tcp.isApprox(X_world_object * p_bar.X_world_tcp));
  EXPECT_FALSE(apply_update(Update::relative_to_object(p_bar), pose_at(0, 0, 1), d, std::nullopt));
}

TEST(Update, SaveStoresCurrentPoseAndKeepsIt) {
  PoseVariables d(2);
  const Pose p_a = pose_at(0.3, 0.2, 0.1, ToolState::Closed);
  auto r = apply_update(Update::save(2), p_a, d, std::nullopt);
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->X_world_tcp.isApprox(p_a.X_world_tcp));
  EXPECT_FALSE(d[0].has_value());
  ASSERT_TRUE(d[1].has_value());
  EXPECT_TRUE(d[1]->X_world_tcp.isApprox(p_a.X_world_tcp));
  EXPECT_EQ(d[1]->tool, ToolState::Closed);
}

TEST(Update, RestoreMovesToVariableAndKeepsVariables) {
  PoseVariables d(1);
  const Pose saved = pose_at(0.3, 0.2, 0.1, ToolState::Closed);
  d[0] = saved;
  auto r = apply_update(Update::restore(1), pose_at(0.5, 0.5, 0.5), d, std::nullopt);
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->X_world_tcp.isApprox(saved.X_world_tcp));
  EXPECT_EQ(r->tool, ToolState::Closed);
  ASSERT_TRUE(d[0]);
}

TEST(Update, RestoreOfUnsetVariableAndBadIndexAreErrors) {
  PoseVariables d(1);
  auto unset = apply_update(Update::restore(1), pose_at(0, 0, 0), d, std::nullopt);
  ASSERT_FALSE(unset);
  EXPECT_NE(unset.error().message.find("not set"), std::string::npos);
  EXPECT_FALSE(apply_update(Update::save(0), pose_at(0, 0, 0), d, std::nullopt));
  EXPECT_FALSE(apply_update(Update::restore(2), pose_at(0, 0, 0), d, std::nullopt));
}

TEST(Update, ToolToggleIsIdentityRelativeWithTool) {
  PoseVariables d;
  const Pose p_a = pose_at(0.4, 0, 0.2, ToolState::Open);
  auto r = apply_update(Update::tool(ToolState::Closed), p_a, d, std::nullopt);
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->X_world_tcp.isApprox(p_a.X_world_tcp));
  EXPECT_EQ(r->tool, ToolState::Closed);
}
