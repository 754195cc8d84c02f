// The study cell as a render::RenderScene: table, arrival rectangle, container, crosses, the
// objects with their class colours and the robot (links, gripper, fingers, wrist camera) from the
// robot model's visual meshes. Built once from a World; update() only rewrites poses.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "render/scene.hpp"
#include "robot/robot_data.hpp"
#include "world/world.hpp"

namespace ersa::cell {

struct MotionFrame;

struct WorldSceneOptions {
  bool draw_robot = true;
  int max_objects = 64;               // drawables reserved for objects (more are still drawn, with one reallocation)
  double marker_thickness = 0.0005;     // m; tape on the table top
};

// Meshes of a file, loaded once per process and shared by every scene (the renderer uploads each
// distinct MeshData once). Throws std::runtime_error naming the file when assimp cannot read it.
std::shared_ptr<const render::MeshData> cached_mesh(const std::string& path);

class WorldScene {
 public:
  // Registers the meshes and adds every drawable at the world's current state.
  explicit WorldScene(const world::World& world, WorldSceneOptions options = {});

  // Rewrites the robot's link poses and the objects' poses from the world's current state.
  // No allocation while the number of objects stays within options.max_objects.
  void update(const world::World& world);
  // The same from a recorded frame (cell/motion_record.hpp) instead of the world's state: the
  // world gives only the robot model and its base. Objects of a class the scene does not know
  // are not drawn.
  void update(const world::World& world, const MotionFrame& frame);

  const render::RenderScene& scene() const { return scene_; }
  render::RenderScene& scene() { return scene_; }
  // X_world_link of every robot link after the last update() (indexed like model.links()).
  const std::vector<Eigen::Isometry3d>& X_world_links() const { return X_world_link_; }
  std::size_t static_drawable_count() const { return static_count_; }
  std::size_t robot_drawable_count() const { return robot_.size(); }
  std::size_t object_drawable_count() const { return scene_.drawables.size() - objects_begin_; }

 private:
  struct RobotPart {
    int link = -1;
    std::size_t drawable = 0;
    Eigen::Isometry3d X_link_geometry = Eigen::Isometry3d::Identity();
  };
  struct ClassLook {
    std::string name;
    render::MeshId mesh = 0;
    Eigen::Vector4f rgba = Eigen::Vector4f::Ones();
    Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  };
  void update_robot(const world::World& world, const robot::Vector7d& q, double finger);
  void update_objects(const world::World& world);
  // The n-th object drawable (n counts up; a class the scene does not know is skipped).
  void put_object(std::size_t& n, int class_index, const Eigen::Isometry3d& X_world_object);

  WorldSceneOptions options_;
  render::RenderScene scene_;
  std::unique_ptr<robot::RobotData> data_;
  std::vector<Eigen::Isometry3d> X_world_link_;
  std::vector<RobotPart> robot_;
  std::vector<ClassLook> classes_;
  std::size_t static_count_ = 0;
  std::size_t objects_begin_ = 0;
};

}  // namespace ersa::cell
