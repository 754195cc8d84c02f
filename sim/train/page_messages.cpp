#include "train/page_messages.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>

#include "cell/world_scene.hpp"

namespace ersa::train {

using nlohmann::json;

double round4(double v) { return std::round(v * 1e4) / 1e4; }

std::string scene_message(const cell::WorldScene& scene) {
  const auto& rs = scene.scene();
  json meshes = json::array();
  for (const auto& m : rs.meshes()) {
    json p = json::array(), n = json::array(), i = json::array();
    for (const auto& v : m->positions)
      for (int k = 0; k < 3; ++k) p.push_back(std::round(v[k] * 1e5) / 1e5);
    for (const auto& v : m->normals)
      for (int k = 0; k < 3; ++k) n.push_back(std::round(v[k] * 1e3) / 1e3);
    for (auto idx : m->indices) i.push_back(idx);
    meshes.push_back({{"p", p}, {"n", n}, {"i", i}});
  }
  return json{{"type", "scene"},
              {"meshes", meshes},
              {"static_count", scene.static_drawable_count()},
              {"robot_count", scene.robot_drawable_count()}}
      .dump();
}

json drawables_json(const cell::WorldScene& scene) {
  json d = json::array();
  for (const auto& dr : scene.scene().drawables) {
    const Eigen::Vector3d& t = dr.X_world_drawable.translation();
    const Eigen::Quaterniond q(dr.X_world_drawable.linear());
    d.push_back({dr.mesh, round4(t.x()), round4(t.y()), round4(t.z()), round4(q.x()), round4(q.y()), round4(q.z()), round4(q.w()),
                 round4(dr.scale.x()), round4(dr.scale.y()), round4(dr.scale.z()), round4(dr.rgba[0]), round4(dr.rgba[1]),
                 round4(dr.rgba[2]), round4(dr.rgba[3])});
  }
  return d;
}

std::string dot_to_svg(const std::string& dot_text, const std::string& tmp_path) {
  {
    std::ofstream f(tmp_path);
    f << dot_text;
  }
  std::string cmd = "dot -Tsvg '" + tmp_path + "' 2>/dev/null";
  std::string svg;
  if (FILE* p = popen(cmd.c_str(), "r")) {
    char buf[4096];
    std::size_t n;
    while ((n = fread(buf, 1, sizeof buf, p)) > 0) svg.append(buf, n);
    if (pclose(p) != 0) svg.clear();
  }
  return svg;
}

}  // namespace ersa::train
