#include "render/scene.hpp"

#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>

namespace ersa::render {
namespace {

constexpr double kPi = 3.14159265358979323846;

void add_quad(MeshData& m, const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c,
              const Eigen::Vector3f& d, const Eigen::Vector3f& n) {
  const auto base = static_cast<std::uint32_t>(m.positions.size());
  for (const auto* p : {&a, &b, &c, &d}) {
    m.positions.push_back(*p);
    m.normals.push_back(n);
  }
  // Counter-clockwise seen from the side the normal points to.
  m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
}

}  // namespace

RenderScene::RenderScene() {
  primitive_ids_[static_cast<int>(Primitive::Box)] = add_mesh(unit_box());
  primitive_ids_[static_cast<int>(Primitive::Cylinder)] = add_mesh(unit_cylinder());
  primitive_ids_[static_cast<int>(Primitive::Sphere)] = add_mesh(unit_sphere());
  primitive_ids_[static_cast<int>(Primitive::Plane)] = add_mesh(unit_plane());
}

MeshId RenderScene::add_mesh(std::shared_ptr<const MeshData> mesh) {
  if (!mesh) throw std::invalid_argument("RenderScene::add_mesh: null mesh");
  if (mesh->normals.size() != mesh->positions.size())
    throw std::invalid_argument("RenderScene::add_mesh: normals and positions differ in count");
  if (mesh->indices.size() % 3 != 0) throw std::invalid_argument("RenderScene::add_mesh: indices not a multiple of 3");
  for (auto i : mesh->indices)
    if (i >= mesh->positions.size()) throw std::invalid_argument("RenderScene::add_mesh: index out of range");
  meshes_.push_back(std::move(mesh));
  return static_cast<MeshId>(meshes_.size() - 1);
}

Drawable& RenderScene::add(MeshId mesh, const Eigen::Vector4f& rgba, const Eigen::Isometry3d& X_world_drawable,
                           const Eigen::Vector3d& scale) {
  if (mesh < 0 || static_cast<std::size_t>(mesh) >= meshes_.size())
    throw std::out_of_range("RenderScene::add: unknown mesh id " + std::to_string(mesh));
  drawables.push_back(Drawable{mesh, rgba, X_world_drawable, scale});
  return drawables.back();
}

std::size_t RenderScene::triangle_count() const {
  std::size_t n = 0;
  for (const auto& d : drawables) n += mesh(d.mesh).triangle_count();
  return n;
}

std::shared_ptr<const MeshData> unit_box() {
  static const auto mesh = [] {
    auto m = std::make_shared<MeshData>();
    const float h = 0.5f;
    using V = Eigen::Vector3f;
    add_quad(*m, V(h, -h, -h), V(h, h, -h), V(h, h, h), V(h, -h, h), V(1, 0, 0));
    add_quad(*m, V(-h, h, -h), V(-h, -h, -h), V(-h, -h, h), V(-h, h, h), V(-1, 0, 0));
    add_quad(*m, V(h, h, -h), V(-h, h, -h), V(-h, h, h), V(h, h, h), V(0, 1, 0));
    add_quad(*m, V(-h, -h, -h), V(h, -h, -h), V(h, -h, h), V(-h, -h, h), V(0, -1, 0));
    add_quad(*m, V(-h, -h, h), V(h, -h, h), V(h, h, h), V(-h, h, h), V(0, 0, 1));
    add_quad(*m, V(-h, h, -h), V(h, h, -h), V(h, -h, -h), V(-h, -h, -h), V(0, 0, -1));
    m->closed = true;
    return m;
  }();
  return mesh;
}

std::shared_ptr<const MeshData> unit_plane() {
  static const auto mesh = [] {
    auto m = std::make_shared<MeshData>();
    using V = Eigen::Vector3f;
    add_quad(*m, V(-0.5f, -0.5f, 0), V(0.5f, -0.5f, 0), V(0.5f, 0.5f, 0), V(-0.5f, 0.5f, 0), V(0, 0, 1));
    return m;
  }();
  return mesh;
}

std::shared_ptr<const MeshData> unit_cylinder(int segments) {
  if (segments < 3) throw std::invalid_argument("unit_cylinder: segments < 3");
  // Cached per tessellation so every scene shares one mesh (and the renderer uploads it once).
  static std::mutex mutex;
  static std::map<int, std::shared_ptr<const MeshData>> cache;
  std::lock_guard lock(mutex);
  if (auto it = cache.find(segments); it != cache.end()) return it->second;
  auto m = std::make_shared<MeshData>();
  cache[segments] = m;
  const float r = 0.5f, h = 0.5f;
  // Side: a ring of vertices at each end with radial normals (smooth shading).
  for (int i = 0; i <= segments; ++i) {
    const double a = 2.0 * kPi * i / segments;
    const float c = static_cast<float>(std::cos(a)), s = static_cast<float>(std::sin(a));
    m->positions.emplace_back(r * c, r * s, -h);
    m->normals.emplace_back(c, s, 0.0f);
    m->positions.emplace_back(r * c, r * s, h);
    m->normals.emplace_back(c, s, 0.0f);
  }
  for (int i = 0; i < segments; ++i) {
    const auto b = static_cast<std::uint32_t>(2 * i);
    m->indices.insert(m->indices.end(), {b, b + 2, b + 3, b, b + 3, b + 1});
  }
  // Caps: a centre vertex and a ring with axial normals (flat shading).
  for (int cap = 0; cap < 2; ++cap) {
    const float z = cap == 0 ? -h : h;
    const float nz = cap == 0 ? -1.0f : 1.0f;
    const auto centre = static_cast<std::uint32_t>(m->positions.size());
    m->positions.emplace_back(0.0f, 0.0f, z);
    m->normals.emplace_back(0.0f, 0.0f, nz);
    for (int i = 0; i < segments; ++i) {
      const double a = 2.0 * kPi * i / segments;
      m->positions.emplace_back(r * static_cast<float>(std::cos(a)), r * static_cast<float>(std::sin(a)), z);
      m->normals.emplace_back(0.0f, 0.0f, nz);
    }
    for (int i = 0; i < segments; ++i) {
      const std::uint32_t a = centre + 1 + static_cast<std::uint32_t>(i);
      const std::uint32_t b = centre + 1 + static_cast<std::uint32_t>((i + 1) % segments);
      if (cap == 1) m->indices.insert(m->indices.end(), {centre, a, b});
      else m->indices.insert(m->indices.end(), {centre, b, a});
    }
  }
  m->closed = true;
  return m;
}

std::shared_ptr<const MeshData> unit_sphere(int slices, int stacks) {
  if (slices < 3 || stacks < 2) throw std::invalid_argument("unit_sphere: too few slices/stacks");
  static std::mutex mutex;
  static std::map<std::pair<int, int>, std::shared_ptr<const MeshData>> cache;
  std::lock_guard lock(mutex);
  if (auto it = cache.find({slices, stacks}); it != cache.end()) return it->second;
  auto m = std::make_shared<MeshData>();
  cache[{slices, stacks}] = m;
  for (int j = 0; j <= stacks; ++j) {
    const double theta = kPi * j / stacks;  // from +z down to -z
    for (int i = 0; i <= slices; ++i) {
      const double phi = 2.0 * kPi * i / slices;
      const Eigen::Vector3f n(static_cast<float>(std::sin(theta) * std::cos(phi)),
                              static_cast<float>(std::sin(theta) * std::sin(phi)),
                              static_cast<float>(std::cos(theta)));
      m->positions.push_back(0.5f * n);
      m->normals.push_back(n);
    }
  }
  const auto row = static_cast<std::uint32_t>(slices + 1);
  for (int j = 0; j < stacks; ++j) {
    for (int i = 0; i < slices; ++i) {
      const std::uint32_t a = static_cast<std::uint32_t>(j) * row + static_cast<std::uint32_t>(i);
      const std::uint32_t b = a + row;
      if (j != 0) m->indices.insert(m->indices.end(), {a, b, a + 1});
      if (j != stacks - 1) m->indices.insert(m->indices.end(), {a + 1, b, b + 1});
    }
  }
  m->closed = true;
  return m;
}

void add_cross(RenderScene& scene, const Eigen::Isometry3d& X_world_cross, double arm_length, double bar_width,
               double thickness, const Eigen::Vector4f& rgba) {
  Eigen::Isometry3d X_cross_bar = Eigen::Isometry3d::Identity();
  X_cross_bar.translation() = Eigen::Vector3d(0, 0, 0.5 * thickness);
  scene.add(Primitive::Box, rgba, X_world_cross * X_cross_bar, Eigen::Vector3d(arm_length, bar_width, thickness));
  scene.add(Primitive::Box, rgba, X_world_cross * X_cross_bar, Eigen::Vector3d(bar_width, arm_length, thickness));
}

void add_rectangle_outline(RenderScene& scene, const Eigen::Isometry3d& X_world_rect, double size_x, double size_y,
                           double line_width, double thickness, const Eigen::Vector4f& rgba) {
  const double z = 0.5 * thickness;
  auto bar = [&](double x, double y, double sx, double sy) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = Eigen::Vector3d(x, y, z);
    scene.add(Primitive::Box, rgba, X_world_rect * X, Eigen::Vector3d(sx, sy, thickness));
  };
  const double hx = 0.5 * (size_x - line_width), hy = 0.5 * (size_y - line_width);
  bar(0, hy, size_x, line_width);
  bar(0, -hy, size_x, line_width);
  bar(hx, 0, line_width, size_y - 2 * line_width);
  bar(-hx, 0, line_width, size_y - 2 * line_width);
}

}  // namespace ersa::render
