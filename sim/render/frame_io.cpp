#include "render/frame_io.hpp"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace ersa::render {

std::string sidecar_path(const std::string& image_path) {
  std::filesystem::path p(image_path);
  p.replace_extension(".json");
  return p.string();
}

nlohmann::json camera_json(const CameraIntrinsics& K, const Eigen::Isometry3d& X, const std::string& kind) {
  Eigen::Quaterniond q(X.rotation());
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // one of the two equal quaternions: w >= 0
  const Eigen::Vector3d t = X.translation();
  nlohmann::json j = {
      {"format", "ersa-camera-frame"},
      {"version", 1},
      {"kind", kind},
      {"width", K.width},
      {"height", K.height},
      {"fx", K.fx},
      {"fy", K.fy},
      {"cx", K.cx},
      {"cy", K.cy},
      {"near", K.near},
      {"far", K.far},
      {"convention", "pinhole; optical frame z forward, x right, y down; integer pixel = pixel centre"},
      {"X_world_camera", {{"position", {t.x(), t.y(), t.z()}}, {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}}}},
  };
  if (kind == "depth") j["depth_unit_m"] = 0.001;
  return j;
}

void parse_camera_json(const nlohmann::json& j, CameraIntrinsics& K, Eigen::Isometry3d& X) {
  auto get = [&](const char* key) -> const nlohmann::json& {
    if (!j.contains(key)) throw std::runtime_error(std::string("camera json: missing field '") + key + "'");
    return j.at(key);
  };
  K.width = get("width").get<int>();
  K.height = get("height").get<int>();
  K.fx = get("fx").get<double>();
  K.fy = get("fy").get<double>();
  K.cx = get("cx").get<double>();
  K.cy = get("cy").get<double>();
  K.near = get("near").get<double>();
  K.far = get("far").get<double>();
  const auto& pose = get("X_world_camera");
  const auto p = pose.at("position").get<std::vector<double>>();
  const auto q = pose.at("quaternion_wxyz").get<std::vector<double>>();
  if (p.size() != 3 || q.size() != 4) throw std::runtime_error("camera json: X_world_camera has wrong sizes");
  X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
}

cv::Mat depth_to_mm(const cv::Mat& depth_m) {
  if (depth_m.type() != CV_32FC1) throw std::invalid_argument("depth_to_mm: need CV_32FC1 metres");
  cv::Mat mm(depth_m.size(), CV_16UC1);
  for (int r = 0; r < depth_m.rows; ++r) {
    const float* s = depth_m.ptr<float>(r);
    auto* d = mm.ptr<std::uint16_t>(r);
    for (int c = 0; c < depth_m.cols; ++c) {
      const double v = std::round(static_cast<double>(s[c]) * 1000.0);
      d[c] = (v > 0.0 && v <= 65535.0) ? static_cast<std::uint16_t>(v) : 0;
    }
  }
  return mm;
}

cv::Mat depth_from_mm(const cv::Mat& depth_mm) {
  if (depth_mm.type() != CV_16UC1) throw std::invalid_argument("depth_from_mm: need CV_16UC1 millimetres");
  cv::Mat m;
  depth_mm.convertTo(m, CV_32FC1, 0.001);
  return m;
}

cv::Mat depth_preview(const cv::Mat& depth_m, double near_m, double far_m) {
  if (depth_m.type() != CV_32FC1) throw std::invalid_argument("depth_preview: need CV_32FC1 metres");
  cv::Mat out(depth_m.size(), CV_8UC1);
  for (int r = 0; r < depth_m.rows; ++r)
    for (int c = 0; c < depth_m.cols; ++c) {
      const double z = depth_m.at<float>(r, c);
      const double t = std::clamp((z - near_m) / (far_m - near_m), 0.0, 1.0);
      out.at<std::uint8_t>(r, c) = z > 0.0 ? static_cast<std::uint8_t>(std::lround(255.0 - 215.0 * t)) : 0;
    }
  return out;
}

void write_png(const std::string& path, const cv::Mat& image) {
  const auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  bool ok = false;
  try {
    ok = cv::imwrite(path, image);
  } catch (const cv::Exception& e) {
    throw std::runtime_error("cannot write image '" + path + "': " + e.what());
  }
  if (!ok) throw std::runtime_error("cannot write image '" + path + "'");
}

namespace {
void write_json(const std::string& path, const nlohmann::json& j) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write '" + path + "'");
  f << j.dump(2) << "\n";
  if (!f) throw std::runtime_error("cannot write '" + path + "'");
}
}  // namespace

void write_colour_frame(const std::string& png_path, const cv::Mat& bgr, const CameraIntrinsics& K,
                        const Eigen::Isometry3d& X_world_camera) {
  write_png(png_path, bgr);
  write_json(sidecar_path(png_path), camera_json(K, X_world_camera, "colour"));
}

void write_depth_frame(const std::string& png_path, const cv::Mat& depth_m, const CameraIntrinsics& K,
                       const Eigen::Isometry3d& X_world_camera) {
  write_png(png_path, depth_to_mm(depth_m));
  write_json(sidecar_path(png_path), camera_json(K, X_world_camera, "depth"));
}

}  // namespace ersa::render
