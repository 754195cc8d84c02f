#include "perception/detector.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>

namespace ersa::perception {
namespace {

constexpr double kPi = 3.14159265358979323846;

double hue_deg(const Eigen::Vector3d& rgb) {
  const double r = rgb.x(), g = rgb.y(), b = rgb.z();
  const double mx = std::max({r, g, b}), mn = std::min({r, g, b});
  if (mx - mn < 1e-9) return 0.0;
  double h;
  if (mx == r) h = 60.0 * std::fmod((g - b) / (mx - mn), 6.0);
  else if (mx == g) h = 60.0 * ((b - r) / (mx - mn) + 2.0);
  else h = 60.0 * ((r - g) / (mx - mn) + 4.0);
  return h < 0 ? h + 360.0 : h;
}

// hsv: 8-bit HSV_FULL (hue 0..255 for 0..360 deg).
cv::Mat class_mask(const cv::Mat& hsv, const ObjectClassInfo& c, const DetectorConfig& cfg) {
  // A lookup table over the 256 hue codes keeps the per-pixel work to three compares.
  const double h0 = hue_deg(c.rgb);
  std::array<bool, 256> hue_ok{};
  for (int h = 0; h < 256; ++h) {
    double dh = std::abs(h * 360.0 / 256.0 - h0);
    dh = std::min(dh, 360.0 - dh);
    hue_ok[static_cast<std::size_t>(h)] = dh <= cfg.hue_tolerance_deg;
  }
  const int s_min = static_cast<int>(std::ceil(cfg.min_saturation * 255.0));
  const int v_min = static_cast<int>(std::ceil(cfg.min_value * 255.0));
  cv::Mat mask(hsv.size(), CV_8UC1);
  for (int r = 0; r < hsv.rows; ++r) {
    const auto* p = hsv.ptr<cv::Vec3b>(r);
    auto* m = mask.ptr<std::uint8_t>(r);
    for (int x = 0; x < hsv.cols; ++x)
      m[x] = (hue_ok[p[x][0]] && p[x][1] >= s_min && p[x][2] >= v_min) ? 255 : 0;
  }
  return mask;
}

// Points of the class's model in its own frame (origin at the centre) whose hull is the outline.
std::vector<Eigen::Vector3d> model_points(const ObjectClassInfo& c) {
  std::vector<Eigen::Vector3d> pts;
  const Eigen::Vector3d h = 0.5 * c.size;
  if (c.shape == ObjectShape::Box) {
    for (int i = 0; i < 8; ++i)
      pts.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
  } else {
    const int n = 64;
    for (int k = 0; k < 2; ++k)
      for (int i = 0; i < n; ++i) {
        const double a = 2.0 * kPi * i / n;
        pts.emplace_back(h.x() * std::cos(a), h.y() * std::sin(a), k ? h.z() : -h.z());
      }
  }
  return pts;
}

double polygon_iou(const std::vector<cv::Point2f>& a, const std::vector<cv::Point2f>& b) {
  std::vector<cv::Point2f> inter;
  const double ai = cv::intersectConvexConvex(a, b, inter, true);
  const double aa = cv::contourArea(a), ab = cv::contourArea(b);
  const double u = aa + ab - std::max(0.0, ai);
  return u > 0 ? std::max(0.0, ai) / u : 0.0;
}

// Minimises f over R^n from x0 with initial steps; small, dependency-free Nelder-Mead.
Eigen::VectorXd nelder_mead(const std::function<double(const Eigen::VectorXd&)>& f, const Eigen::VectorXd& x0,
                            const Eigen::VectorXd& step, int max_iter, double& fbest, double tolerance) {
  const int n = static_cast<int>(x0.size());
  std::vector<Eigen::VectorXd> s(n + 1, x0);
  std::vector<double> fs(n + 1);
  for (int i = 0; i < n; ++i) s[i + 1][i] += step[i];
  for (int i = 0; i <= n; ++i) fs[i] = f(s[i]);
  for (int it = 0; it < max_iter; ++it) {
    std::vector<int> idx(n + 1);
    for (int i = 0; i <= n; ++i) idx[i] = i;
    std::sort(idx.begin(), idx.end(), [&](int a, int b) { return fs[a] < fs[b]; });
    const int best = idx[0], worst = idx[n], second = idx[n - 1];
    double size = 0;
    for (int i = 1; i <= n; ++i) size = std::max(size, ((s[idx[i]] - s[best]).cwiseQuotient(step)).cwiseAbs().maxCoeff());
    if (size < tolerance) break;  // simplex smaller than this fraction of the initial step
    Eigen::VectorXd c = Eigen::VectorXd::Zero(n);
    for (int i = 0; i < n; ++i) c += s[idx[i]];
    c /= n;
    const Eigen::VectorXd xr = c + (c - s[worst]);
    const double fr = f(xr);
    if (fr < fs[best]) {
      const Eigen::VectorXd xe = c + 2.0 * (c - s[worst]);
      const double fe = f(xe);
      if (fe < fr) { s[worst] = xe; fs[worst] = fe; }
      else { s[worst] = xr; fs[worst] = fr; }
    } else if (fr < fs[second]) {
      s[worst] = xr;
      fs[worst] = fr;
    } else {
      const Eigen::VectorXd xc = fr < fs[worst] ? c + 0.5 * (xr - c) : c + 0.5 * (s[worst] - c);
      const double fc = f(xc);
      if (fc < std::min(fr, fs[worst])) {
        s[worst] = xc;
        fs[worst] = fc;
      } else {
        for (int i = 1; i <= n; ++i) {
          s[idx[i]] = s[best] + 0.5 * (s[idx[i]] - s[best]);
          fs[idx[i]] = f(s[idx[i]]);
        }
      }
    }
  }
  const int b = static_cast<int>(std::min_element(fs.begin(), fs.end()) - fs.begin());
  fbest = fs[b];
  return s[b];
}

double fold_yaw(double yaw, double period) {
  if (period <= 0.0) return 0.0;
  double y = std::fmod(yaw + 0.5 * period, period);
  if (y < 0) y += period;
  return y - 0.5 * period;
}

struct Blob {
  int label = 0;
  cv::Rect box;
  int pixels = 0;
  std::vector<cv::Point2f> outline;  // convex, colour pixel coordinates
  cv::Point2d centroid;
  std::vector<Eigen::Vector3d> points_world;  // registered depth points of the blob
  bool cut = false;
};

}  // namespace

ersa::PerceptionResult detect_objects(const RgbdFrame& frame, const ObjectDatabase& db, const DetectorConfig& cfg) {
  ersa::PerceptionResult result;
  result.X_world_camera = frame.X_world_colour;
  if (frame.colour.empty() || frame.colour.type() != CV_8UC3) return result;
  const auto& Kc = frame.K_colour;
  cv::Mat hsv;
  cv::cvtColor(frame.colour, hsv, cv::COLOR_BGR2HSV_FULL);

  const Eigen::Isometry3d X_colour_world = frame.X_world_colour.inverse(Eigen::Isometry);
  const bool have_depth = !frame.depth.empty() && frame.depth.type() == CV_32FC1;
  const Eigen::Isometry3d X_colour_depth = X_colour_world * frame.X_world_depth;
  // Depth registered into the colour image, computed once when the first blob needs it: for
  // each valid depth pixel, the colour pixel that sees its point and the point in the world.
  struct DepthSample {
    int colour_index;
    bool at_border;
    Eigen::Vector3f p_world;
  };
  std::vector<DepthSample> registered;
  bool registered_done = false;
  auto register_depth = [&]() {
    registered_done = true;
    if (!have_depth) return;
    const auto& Kd = frame.K_depth;
    const int md = cfg.border_margin_px;
    registered.reserve(static_cast<std::size_t>(frame.depth.total()));
    for (int v = 0; v < frame.depth.rows; ++v) {
      const float* row = frame.depth.ptr<float>(v);
      for (int u = 0; u < frame.depth.cols; ++u) {
        const double z = row[u];
        if (z <= 0.0) continue;
        const Eigen::Vector3d p_c = X_colour_depth * render::back_project(Kd, u, v, z);
        if (p_c.z() <= 1e-6) continue;
        const double uc = Kc.fx * p_c.x() / p_c.z() + Kc.cx, vc = Kc.fy * p_c.y() / p_c.z() + Kc.cy;
        const int cu = static_cast<int>(std::floor(uc + 0.5)), cv_ = static_cast<int>(std::floor(vc + 0.5));
        if (cu < 0 || cv_ < 0 || cu >= Kc.width || cv_ >= Kc.height) continue;
        const bool border = u < md || v < md || u >= frame.depth.cols - md || v >= frame.depth.rows - md;
        registered.push_back({cv_ * Kc.width + cu, border, (frame.X_world_colour * p_c).cast<float>()});
      }
    }
  };

  for (const auto& cls : db.classes) {
    const cv::Mat mask = class_mask(hsv, cls, cfg);
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
    std::vector<Blob> blobs;
    std::vector<int> blob_of_label(static_cast<std::size_t>(n), -1);
    for (int l = 1; l < n; ++l) {
      const int area = stats.at<int>(l, cv::CC_STAT_AREA);
      if (area < cfg.min_blob_pixels) continue;
      Blob b;
      b.label = l;
      b.pixels = area;
      b.box = cv::Rect(stats.at<int>(l, cv::CC_STAT_LEFT), stats.at<int>(l, cv::CC_STAT_TOP),
                       stats.at<int>(l, cv::CC_STAT_WIDTH), stats.at<int>(l, cv::CC_STAT_HEIGHT));
      b.centroid = {centroids.at<double>(l, 0), centroids.at<double>(l, 1)};
      const int m = cfg.border_margin_px;
      b.cut = b.box.x < m || b.box.y < m || b.box.x + b.box.width > Kc.width - m ||
              b.box.y + b.box.height > Kc.height - m;
      // Outline: boundary pixel centres widened by half a pixel (a pixel is in the mask when
      // its centre is inside the true outline), then the convex hull (the objects are convex).
      std::vector<std::vector<cv::Point>> contours;
      const cv::Mat blob_mask = labels(b.box) == l;  // only the bounding box: no full-size image per blob
      cv::findContours(blob_mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE, b.box.tl());
      std::vector<cv::Point2f> pts;
      for (const auto& c : contours)
        for (const auto& p : c)
          for (const auto& o : {cv::Point2f(0.5f, 0), cv::Point2f(-0.5f, 0), cv::Point2f(0, 0.5f), cv::Point2f(0, -0.5f)})
            pts.push_back(cv::Point2f(static_cast<float>(p.x), static_cast<float>(p.y)) + o);
      cv::convexHull(pts, b.outline);
      blob_of_label[static_cast<std::size_t>(l)] = static_cast<int>(blobs.size());
      blobs.push_back(std::move(b));
    }
    if (blobs.empty()) continue;

    // The blob's depth points; an object reaching the depth image's border is cut in depth.
    if (!registered_done) register_depth();
    for (const auto& d : registered) {
      const int b = blob_of_label[static_cast<std::size_t>(labels.at<int>(d.colour_index / Kc.width, d.colour_index % Kc.width))];
      if (b < 0) continue;
      auto& blob = blobs[static_cast<std::size_t>(b)];
      blob.points_world.push_back(d.p_world.cast<double>());
      if (d.at_border) blob.cut = true;
    }

    const std::vector<Eigen::Vector3d> model = model_points(cls);
    const double z_centre = cfg.table_z + 0.5 * cls.height();
    for (auto& b : blobs) {
      if (b.cut && !cfg.report_partial) continue;
      // Initial position: the blob centre's ray at mid height; refined by the top-face depth
      // points when the top face is far enough from the depth camera to be measured.
      Eigen::Vector2d xy0;
      {
        const Eigen::Vector3d ray_c = render::back_project(Kc, b.centroid.x, b.centroid.y, 1.0);
        const Eigen::Vector3d o = frame.X_world_colour.translation();
        const Eigen::Vector3d d = frame.X_world_colour.linear() * ray_c;
        if (std::abs(d.z()) < 1e-9) continue;
        const double t = (z_centre - o.z()) / d.z();
        if (t <= 0) continue;
        xy0 = (o + t * d).head<2>();
      }
      double top_height = std::numeric_limits<double>::quiet_NaN();
      const Eigen::Vector3d p_top_depth =
          frame.X_world_depth.inverse(Eigen::Isometry) * Eigen::Vector3d(xy0.x(), xy0.y(), cfg.table_z + cls.height());
      const bool top_measurable = p_top_depth.z() > cfg.depth_min_range + cfg.depth_range_margin;
      if (top_measurable && b.points_world.size() >= std::size_t(cfg.min_top_points)) {
        std::vector<double> zs;
        for (const auto& p : b.points_world) zs.push_back(p.z());
        const auto k90 = static_cast<std::size_t>(cfg.top_quantile * static_cast<double>(zs.size() - 1));
        std::nth_element(zs.begin(), zs.begin() + static_cast<long>(k90), zs.end());
        const double z_top = zs[k90];
        top_height = z_top - cfg.table_z;
        Eigen::Vector2d s = Eigen::Vector2d::Zero();
        int k = 0;
        for (const auto& p : b.points_world)
          if (p.z() > z_top - cfg.top_band) {
            s += p.head<2>();
            ++k;
          }
        if (k > 0) xy0 = s / k;
      }
      if (!std::isnan(top_height) && std::abs(top_height - cls.height()) > cfg.max_height_error) continue;

      auto cost = [&](const Eigen::VectorXd& q) {
        const Eigen::Matrix3d R = Eigen::AngleAxisd(q.size() > 2 ? q[2] : 0.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        const Eigen::Vector3d t(q[0], q[1], z_centre);
        std::vector<cv::Point2f> proj;
        proj.reserve(model.size());
        for (const auto& p : model) {
          const Eigen::Vector3d pc = X_colour_world * (t + R * p);
          if (pc.z() < cfg.min_projection_depth) return 1.0;
          const auto uv = render::project(Kc, pc);
          proj.emplace_back(static_cast<float>(uv->x()), static_cast<float>(uv->y()));
        }
        std::vector<cv::Point2f> hull;
        cv::convexHull(proj, hull);
        return 1.0 - polygon_iou(hull, b.outline);
      };
      double best_cost = 2.0;
      Eigen::VectorXd best;
      const bool has_yaw = cls.symmetry_angle > 0.0;
      const double period = has_yaw ? cls.symmetry_angle : 0.0;
      const int starts = has_yaw ? 4 : 1;
      for (int s = 0; s < starts; ++s) {
        // (x, y) and, for objects with a finite symmetry, yaw. (Filled element-wise: a comma
        // initializer of the wrong length wrote past the 2-vector of the cylinder; ASan run.)
        Eigen::VectorXd x0(has_yaw ? 3 : 2), step(has_yaw ? 3 : 2);
        x0[0] = xy0.x();
        x0[1] = xy0.y();
        step[0] = step[1] = cfg.fit_step_m;
        if (has_yaw) {
          x0[2] = -0.5 * period + period * (s + 0.5) / starts;
          step[2] = cfg.fit_step_rad;
        }
        double c = 0;
        Eigen::VectorXd x = nelder_mead(cost, x0, step, cfg.fit_iterations, c, cfg.fit_tolerance);
        // A restart from the optimum shakes Nelder-Mead out of a collapsed simplex.
        x = nelder_mead(cost, x, cfg.fit_restart_scale * step, cfg.fit_restart_iterations, c, cfg.fit_tolerance);
        if (c < best_cost) {
          best_cost = c;
          best = x;
        }
      }
      const double iou = 1.0 - best_cost;
      if (iou < cfg.min_iou && !b.cut) continue;

      ersa::Detection d;
      d.object_class = cls.name;
      d.symmetry_angle = cls.symmetry_angle;
      d.partial = b.cut;
      const double yaw = has_yaw ? fold_yaw(best[2], period) : 0.0;
      d.X_world_object = Eigen::Isometry3d::Identity();
      d.X_world_object.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      d.X_world_object.translation() = Eigen::Vector3d(best[0], best[1], z_centre);
      double conf = iou;
      if (!std::isnan(top_height))
        conf *= std::clamp(1.0 - std::abs(top_height - cls.height()) / cfg.max_height_error, 0.0, 1.0) * 0.5 + 0.5;
      d.confidence = b.cut ? 0.0 : conf;
      result.detections.push_back(std::move(d));
    }
  }
  return result;
}

}  // namespace ersa::perception
