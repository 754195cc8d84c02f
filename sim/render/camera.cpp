#include "render/camera.hpp"

#include <cmath>
#include <stdexcept>

namespace ersa::render {

double CameraIntrinsics::hfov() const {
  return std::atan((cx + 0.5) / fx) + std::atan((width - cx - 0.5) / fx);
}
double CameraIntrinsics::vfov() const {
  return std::atan((cy + 0.5) / fy) + std::atan((height - cy - 0.5) / fy);
}

CameraIntrinsics d435_colour_640x480() { return {640, 480, 613.8, 613.9, 317.1, 248.8, 0.01, 20.0}; }
CameraIntrinsics d435_colour_1280x720() { return {1280, 720, 920.7, 920.8, 635.6, 373.1, 0.01, 20.0}; }
CameraIntrinsics d435_depth_640x480() { return {640, 480, 382.6, 382.6, 319.0, 246.3, 0.01, 20.0}; }
CameraIntrinsics d435_depth_1280x720() { return {1280, 720, 637.6, 637.6, 638.3, 370.5, 0.01, 20.0}; }

std::optional<CameraIntrinsics> intrinsics_preset(const std::string& name) {
  if (name == "d435_colour_640x480") return d435_colour_640x480();
  if (name == "d435_colour_1280x720") return d435_colour_1280x720();
  if (name == "d435_depth_640x480") return d435_depth_640x480();
  if (name == "d435_depth_1280x720") return d435_depth_1280x720();
  return std::nullopt;
}

CameraIntrinsics intrinsics_from_hfov(int width, int height, double hfov_rad, double near, double far) {
  if (width <= 0 || height <= 0 || !(hfov_rad > 0.0 && hfov_rad < 3.1))
    throw std::invalid_argument("intrinsics_from_hfov: bad size or field of view");
  const double f = 0.5 * width / std::tan(0.5 * hfov_rad);
  return {width, height, f, f, 0.5 * width - 0.5, 0.5 * height - 0.5, near, far};
}

std::optional<Eigen::Vector2d> project(const CameraIntrinsics& K, const Eigen::Vector3d& p) {
  if (p.z() <= 0.0) return std::nullopt;
  return Eigen::Vector2d(K.fx * p.x() / p.z() + K.cx, K.fy * p.y() / p.z() + K.cy);
}

Eigen::Vector3d back_project(const CameraIntrinsics& K, double u, double v, double z) {
  return Eigen::Vector3d((u - K.cx) / K.fx * z, (v - K.cy) / K.fy * z, z);
}

Eigen::Isometry3d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up_world) {
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d x = z.cross(up_world);  // right = forward x up (with y down)
  if (x.norm() < 1e-9) throw std::invalid_argument("look_at: viewing direction parallel to up");
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear().col(0) = x;
  X.linear().col(1) = y;
  X.linear().col(2) = z;
  X.translation() = eye;
  return X;
}

Eigen::Matrix4d gl_projection(const CameraIntrinsics& K) {
  const double W = K.width, H = K.height, n = K.near, f = K.far;
  if (!(n > 0.0 && f > n)) throw std::invalid_argument("gl_projection: need 0 < near < far");
  // Derivation (docs/rendering.md): with eye coords (xe, ye, ze) = (x, -y, -z) and w_clip = -ze,
  // x_ndc = 2 (u + 0.5) / W - 1 and y_ndc = 1 - 2 (v + 0.5) / H reproduce the pinhole pixel.
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  P(0, 0) = 2.0 * K.fx / W;
  P(0, 2) = 1.0 - 2.0 * (K.cx + 0.5) / W;
  P(1, 1) = 2.0 * K.fy / H;
  P(1, 2) = 2.0 * (K.cy + 0.5) / H - 1.0;
  P(2, 2) = -(f + n) / (f - n);
  P(2, 3) = -2.0 * f * n / (f - n);
  P(3, 2) = -1.0;
  return P;
}

Eigen::Matrix4d gl_view(const Eigen::Isometry3d& X_world_camera) {
  // GL eye = optical frame rotated by pi about x: (x, y, z)_gl = (x, -y, -z)_optical.
  Eigen::Matrix4d flip = Eigen::Matrix4d::Identity();
  flip(1, 1) = -1.0;
  flip(2, 2) = -1.0;
  return flip * X_world_camera.inverse(Eigen::Isometry).matrix();
}

}  // namespace ersa::render
