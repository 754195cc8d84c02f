// A plain scene description for the renderer: meshes registered once, drawables posed per frame.
// Knows nothing about physics; the world fills it from its own state each frame.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <vector>

namespace ersa::render {

// Triangle mesh in its own frame, metres. normals.size() == positions.size().
struct MeshData {
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3f> normals;
  std::vector<std::uint32_t> indices;  // three per triangle
  // A closed surface with every triangle counter-clockwise seen from outside: an opaque drawing
  // of it may skip back faces (they are always behind its front faces). The unit box, cylinder
  // and sphere are; meshes from files are not assumed to be.
  bool closed = false;
  std::size_t triangle_count() const { return indices.size() / 3; }
};

using MeshId = int;

// Built-in unit primitives, each fitting the unit cube [-0.5, 0.5]^3 around its origin, so a
// drawable's `scale` is directly its size: box (sx, sy, sz); cylinder along z (diameter, diameter,
// height); sphere (diameter x3); plane in xy with normal +z (sx, sy, ignored).
enum class Primitive { Box, Cylinder, Sphere, Plane };

struct Drawable {
  MeshId mesh = 0;
  Eigen::Vector4f rgba = Eigen::Vector4f(0.7f, 0.7f, 0.7f, 1.0f);
  Eigen::Isometry3d X_world_drawable = Eigen::Isometry3d::Identity();
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();  // applied in the drawable's frame first
};

// Meshes are held by shared_ptr: the renderer uploads each distinct mesh once and keeps it
// (keyed by the pointer) for as long as it lives, so re-filling drawables every frame is cheap.
class RenderScene {
 public:
  RenderScene();  // registers the four primitives

  MeshId add_mesh(std::shared_ptr<const MeshData> mesh);
  MeshId primitive(Primitive p) const { return primitive_ids_[static_cast<int>(p)]; }
  const std::vector<std::shared_ptr<const MeshData>>& meshes() const { return meshes_; }
  const MeshData& mesh(MeshId id) const { return *meshes_.at(static_cast<std::size_t>(id)); }

  // Drawables are the per-frame part: clear and refill them, or edit poses in place.
  std::vector<Drawable> drawables;
  void clear_drawables() { drawables.clear(); }
  Drawable& add(MeshId mesh, const Eigen::Vector4f& rgba, const Eigen::Isometry3d& X_world_drawable,
                const Eigen::Vector3d& scale = Eigen::Vector3d::Ones());
  Drawable& add(Primitive p, const Eigen::Vector4f& rgba, const Eigen::Isometry3d& X_world_drawable,
                const Eigen::Vector3d& scale) {
    return add(primitive(p), rgba, X_world_drawable, scale);
  }

  std::size_t triangle_count() const;  // of all drawables, for benchmarks and logs

 private:
  std::vector<std::shared_ptr<const MeshData>> meshes_;
  MeshId primitive_ids_[4] = {0, 0, 0, 0};
};

// Unit primitive meshes (shared, immutable, built once per process).
std::shared_ptr<const MeshData> unit_box();
std::shared_ptr<const MeshData> unit_cylinder(int segments = 48);
std::shared_ptr<const MeshData> unit_sphere(int slices = 32, int stacks = 16);
std::shared_ptr<const MeshData> unit_plane();

// A cross marker lying on a surface: two thin flat bars (black by default) centred at the
// frame's origin, bars along the frame's x and y, bottom face on the frame's xy plane.
void add_cross(RenderScene& scene, const Eigen::Isometry3d& X_world_cross, double arm_length = 0.06,
               double bar_width = 0.006, double thickness = 0.0005,
               const Eigen::Vector4f& rgba = Eigen::Vector4f(0.02f, 0.02f, 0.02f, 1.0f));

// A rectangle outline lying on a surface (e.g. the arrival rectangle): four thin flat bars whose
// outer edges bound size_x x size_y around the frame's origin.
void add_rectangle_outline(RenderScene& scene, const Eigen::Isometry3d& X_world_rect, double size_x,
                           double size_y, double line_width = 0.008, double thickness = 0.0005,
                           const Eigen::Vector4f& rgba = Eigen::Vector4f(0.02f, 0.02f, 0.02f, 1.0f));

}  // namespace ersa::render
