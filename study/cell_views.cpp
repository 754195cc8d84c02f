#include "study/cell_views.hpp"

#include <cmath>

#include "cell/cameras.hpp"
#include "cell/cell_perception.hpp"
#include "cell/world_scene.hpp"
#include "perception/detector.hpp"
#include "render/frame_io.hpp"
#include "render/renderer.hpp"
#include "world/world.hpp"

namespace study {

PerceptionFactory wrist_camera_perception_factory(std::uint64_t seed, ersa::cell::CellPerceptionConfig config) {
  return [seed, config](world::World& w) -> std::unique_ptr<ersa::PerceptionPort> {
    ersa::cell::CellPerceptionConfig c = config;
    c.seed = seed;
    return std::make_unique<ersa::cell::CellPerception>(w, c);
  };
}

struct CameraRecorder::Impl {
  ersa::render::Renderer renderer;
  ersa::cell::WorldScene scene;
  ersa::cell::CellCamera camera;
  ersa::cell::CameraFrame frame;
  Impl(const world::World& w, const std::string& name) : scene(w) {
    const auto cams = ersa::cell::cell_cameras(w.cell(), w.robot_model());
    const auto* c = ersa::cell::find_camera(cams, name);
    if (!c) throw std::runtime_error("camera '" + name + "' is not one of: " + ersa::cell::camera_names(cams));
    camera = *c;
  }
};

CameraRecorder::CameraRecorder(const world::World& world, const std::string& camera)
    : impl_(std::make_unique<Impl>(world, camera)) {}
CameraRecorder::~CameraRecorder() = default;

void CameraRecorder::write_png(const world::World& world, const std::string& path) {
  ersa::render::write_png(path, render(world));
}

const cv::Mat& CameraRecorder::render(const world::World& world) {
  impl_->scene.update(world);
  ersa::cell::render_camera(impl_->renderer, impl_->scene, impl_->camera, false, 0, impl_->frame);
  return impl_->frame.colour;
}

nlohmann::json top_camera_check(const world::World& w, const std::string& png_path, const ImageCheckConfig& cfg) {
  using nlohmann::json;
  ersa::render::Renderer renderer;
  // Without the robot: the arm in its final pose may hide an object from the top camera.
  ersa::cell::WorldSceneOptions so;
  so.draw_robot = !cfg.hide_robot;
  ersa::cell::WorldScene scene(w, so);
  const auto cams = ersa::cell::cell_cameras(w.cell(), w.robot_model());
  const auto* cam = ersa::cell::find_camera(cams, "top");
  if (!cam) return {{"available", false}, {"reason", "no top camera"}};
  ersa::cell::CameraFrame frame;
  ersa::cell::render_camera(renderer, scene, *cam, true, 0, frame);
  if (!png_path.empty()) ersa::render::write_png(png_path, frame.colour);
  const auto f = ersa::cell::rgbd_frame(frame);
  const auto db = ersa::cell::object_database(w.cell());
  const auto seen = ersa::perception::detect_objects(f, db, {});

  // Ground truth: objects resting upright on the table by the task checker's own definition
  // (at rest, released, bottom on the table top, tilt <= its upright tolerance).
  struct Truth {
    int id;
    std::string cls;
    Eigen::Vector3d p;
  };
  std::vector<Truth> truth;
  for (const auto& o : w.objects()) {
    if (!w.cell().find_class(o.class_name) || !resting_upright_on_table(w, o.id, cfg.checker)) continue;
    truth.push_back({o.id, o.class_name, o.X_world_object.translation()});
  }
  std::vector<bool> used(seen.detections.size(), false);
  json missing = json::array(), extra = json::array(), matched = json::array();
  for (const auto& t : truth) {
    int best = -1;
    double best_d = cfg.position_tolerance;
    for (std::size_t i = 0; i < seen.detections.size(); ++i) {
      const auto& d = seen.detections[i];
      if (used[i] || d.object_class != t.cls) continue;
      const Eigen::Vector3d q = d.X_world_object.translation();
      const double dist = std::hypot(q.x() - t.p.x(), q.y() - t.p.y());
      if (dist <= best_d) best = int(i), best_d = dist;
    }
    if (best < 0) {
      missing.push_back({{"id", t.id}, {"class", t.cls}, {"position", {t.p.x(), t.p.y(), t.p.z()}}});
    } else {
      used[std::size_t(best)] = true;
      matched.push_back({{"id", t.id}, {"class", t.cls}, {"error_mm", std::round(best_d * 1e6) / 1e3}});
    }
  }
  for (std::size_t i = 0; i < seen.detections.size(); ++i) {
    if (used[i]) continue;
    const Eigen::Vector3d q = seen.detections[i].X_world_object.translation();
    extra.push_back({{"class", seen.detections[i].object_class}, {"position", {q.x(), q.y(), q.z()}}});
  }
  return {{"available", true},
          {"camera", "top"},
          {"robot_drawn", !cfg.hide_robot},
          {"agree", missing.empty() && extra.empty()},
          {"ground_truth", truth.size()},
          {"detected", seen.detections.size()},
          {"matched", matched},
          {"missing", missing},
          {"extra", extra}};
}

}  // namespace study
