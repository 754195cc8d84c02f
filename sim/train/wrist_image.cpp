#include "train/wrist_image.hpp"

#include <stdexcept>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cell/cameras.hpp"
#include "cell/world_scene.hpp"
#include "render/renderer.hpp"
#include "world/world.hpp"

namespace ersa::train {

WristImage::WristImage(int width, int height) : width_(width), height_(height) {}
WristImage::~WristImage() = default;

std::string WristImage::jpeg(const world::World& world, const cell::WorldScene& scene, std::uint64_t seed) {
  if (!renderer_) {
    const auto cams = cell::cell_cameras(world.cell(), world.robot_model());
    const auto* c = cell::find_camera(cams, "wrist");
    if (!c) throw std::runtime_error("no wrist camera");
    camera_ = std::make_unique<cell::CellCamera>(*c);
    renderer_ = std::make_unique<render::Renderer>();
  }
  cell::CameraFrame frame;
  cell::render_camera(*renderer_, scene, *camera_, false, seed, frame);
  cv::Mat small;
  cv::resize(frame.colour, small, cv::Size(width_, height_), 0, 0, cv::INTER_AREA);
  std::vector<unsigned char> jpg;
  cv::imencode(".jpg", small, jpg, {cv::IMWRITE_JPEG_QUALITY, 80});
  return std::string(jpg.begin(), jpg.end());
}

}  // namespace ersa::train
