#include "cell/world_scene.hpp"

#include "cell/motion_record.hpp"

#include <map>
#include <mutex>
#include <stdexcept>

#include "render/mesh_loader.hpp"
#include "robot/kinematics.hpp"

namespace ersa::cell {
namespace {

Eigen::Isometry3d at(double x, double y, double z, double yaw = 0.0) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

Eigen::Vector4f rgba(const world::Rgb& c, double a = 1.0) {
  return Eigen::Vector4f(float(c[0]), float(c[1]), float(c[2]), float(a));
}

}  // namespace

std::shared_ptr<const render::MeshData> cached_mesh(const std::string& path) {
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const render::MeshData>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(path);
  if (it != cache.end()) return it->second;
  auto mesh = render::load_mesh(path);
  if (!mesh) throw std::runtime_error(mesh.error().message);
  cache.emplace(path, *mesh);
  return *mesh;
}

WorldScene::WorldScene(const world::World& world, WorldSceneOptions options) : options_(options) {
  const world::CellConfig& s = world.cell();
  const double mt = options_.marker_thickness;

  // Table: its top at z = 0.
  const auto& t = s.table;
  scene_.add(render::Primitive::Box, rgba(t.colour), at(t.center[0], t.center[1], -0.5 * t.thickness),
             {t.size[0], t.size[1], t.thickness});
  // The room: four legs under the slab's corners and the floor at their foot (as the world builds them, world_build.cpp).
  const double leg_h = t.height - t.thickness, lw = t.leg_width;
  for (int sx : {-1, 1})
    for (int sy : {-1, 1})
      scene_.add(render::Primitive::Box, rgba(t.colour),
                 at(t.center[0] + sx * (0.5 * t.size[0] - 0.5 * lw), t.center[1] + sy * (0.5 * t.size[1] - 0.5 * lw), -t.thickness - 0.5 * leg_h),
                 {lw, lw, leg_h});
  scene_.add(render::Primitive::Box, rgba(t.floor_colour), at(t.center[0], t.center[1], -t.height - 0.05), {8.0, 8.0, 0.1});
  // The fixtures in the scenario's order: tape outlines, crosses, and the same solid boxes the
  // world collides with (world::fixture_solids).
  for (const auto& f : s.fixtures) {
    switch (f.kind) {
      case world::FixtureKind::Area:
        render::add_rectangle_outline(scene_, at(f.center[0], f.center[1], 0.0, f.yaw), f.size[0], f.size[1], f.line_width, mt, rgba(f.colour));
        break;
      case world::FixtureKind::Marks:
        for (std::size_t i = 0; i < f.positions.size(); ++i) {
          const Eigen::Vector2d p = world::mark_xy(f, i);
          render::add_cross(scene_, at(p.x(), p.y(), 0.0, f.yaw), f.mark_size, f.line_width, mt, rgba(f.colour));
        }
        break;
      case world::FixtureKind::Container:
        for (const auto& b : world::fixture_solids(f)) scene_.add(render::Primitive::Box, rgba(f.colour), b.X_world_box, b.size);
        break;
    }
  }
  static_count_ = scene_.drawables.size();

  // Robot: every visual of every link, meshes registered once.
  const auto& model = world.robot_model();
  data_ = std::make_unique<robot::RobotData>(model);
  X_world_link_.assign(model.links().size(), Eigen::Isometry3d::Identity());
  if (options_.draw_robot) {
    std::map<const render::MeshData*, render::MeshId> ids;
    for (std::size_t li = 0; li < model.links().size(); ++li) {
      for (const auto& v : model.links()[li].visuals) {
        const auto& g = v.geometry;
        render::MeshId mesh = 0;
        Eigen::Vector3d scale = Eigen::Vector3d::Ones();
        switch (g.type) {
          case robot::Geometry::Type::mesh: {
            auto data = cached_mesh(g.mesh_path);
            auto it = ids.find(data.get());
            mesh = it != ids.end() ? it->second : (ids[data.get()] = scene_.add_mesh(data));
            scale = g.mesh_scale;
            break;
          }
          case robot::Geometry::Type::box:
            mesh = scene_.primitive(render::Primitive::Box);
            scale = g.box_size;
            break;
          case robot::Geometry::Type::cylinder:
            mesh = scene_.primitive(render::Primitive::Cylinder);
            scale = Eigen::Vector3d(2 * g.radius, 2 * g.radius, g.length);
            break;
          case robot::Geometry::Type::sphere:
            mesh = scene_.primitive(render::Primitive::Sphere);
            scale = Eigen::Vector3d::Constant(2 * g.radius);
            break;
        }
        RobotPart part;
        part.link = int(li);
        part.drawable = scene_.drawables.size();
        part.X_link_geometry = v.X_link_geometry;
        robot_.push_back(part);
        scene_.add(mesh, v.rgba.cast<float>(), Eigen::Isometry3d::Identity(), scale);
      }
    }
  }

  // Objects: one look per class; drawables appended after everything else.
  for (const auto& oc : s.object_classes) {
    ClassLook look;
    look.name = oc.name;
    look.rgba = rgba(oc.colour);
    look.mesh = scene_.primitive(oc.shape == world::Shape::Box ? render::Primitive::Box : render::Primitive::Cylinder);
    const auto e = oc.extents();
    look.scale = Eigen::Vector3d(e[0], e[1], e[2]);
    classes_.push_back(look);
  }
  objects_begin_ = scene_.drawables.size();
  scene_.drawables.reserve(objects_begin_ + std::size_t(std::max(0, options_.max_objects)));
  update(world);
}

void WorldScene::update(const world::World& world) {
  update_robot(world, world.q(), 0.5 * world.finger_opening());
  update_objects(world);
}

void WorldScene::update(const world::World& world, const MotionFrame& frame) {
  update_robot(world, frame.q, frame.finger);
  std::size_t n = 0;
  for (const auto& o : frame.objects) put_object(n, o.class_index, o.X_world_object);
  scene_.drawables.resize(objects_begin_ + n);
}

void WorldScene::put_object(std::size_t& n, int class_index, const Eigen::Isometry3d& X_world_object) {
  if (class_index < 0 || std::size_t(class_index) >= classes_.size()) return;
  const ClassLook& look = classes_[std::size_t(class_index)];
  const std::size_t k = objects_begin_ + n++;
  if (k >= scene_.drawables.size()) scene_.drawables.emplace_back();
  auto& d = scene_.drawables[k];
  d.mesh = look.mesh;
  d.rgba = look.rgba;
  d.scale = look.scale;
  d.X_world_drawable = X_world_object;
}

void WorldScene::update_robot(const world::World& world, const robot::Vector7d& q, double finger) {
  // Forward kinematics of the robot model (the same as X_world_tcp() and the camera pose), fingers
  // at their mean opening (the gear constraint keeps them equal).
  robot::link_poses(world.robot_model(), *data_, q, finger);
  for (std::size_t i = 0; i < X_world_link_.size(); ++i) X_world_link_[i] = world.X_world_base() * data_->X_base_link[i];
  for (const auto& p : robot_)
    scene_.drawables[p.drawable].X_world_drawable = X_world_link_[std::size_t(p.link)] * p.X_link_geometry;
}

void WorldScene::update_objects(const world::World& world) {
  // Straight from the world's bodies (no copy of the object states); the drawables stay within
  // their reserved capacity. classes_ is indexed like scenario().object_classes.
  std::size_t n = 0;
  world.for_each_object_pose([&](int, int class_index, const Eigen::Isometry3d& X_world_object) {
    put_object(n, class_index, X_world_object);
  });
  scene_.drawables.resize(objects_begin_ + n);
}

}  // namespace ersa::cell
