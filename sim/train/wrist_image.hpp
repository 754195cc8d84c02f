// The wrist camera's picture for the training page (a live session and a replay send the same):
// the scene as it is, rendered with OSMesa from the wrist camera and sent as a small JPEG in a
// binary frame. The renderer and the camera are made at the first picture.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

namespace ersa::cell {
class WorldScene;
struct CellCamera;
}  // namespace ersa::cell
namespace ersa::render {
class Renderer;
}
namespace world {
class World;
}

namespace ersa::train {

class WristImage {
 public:
  WristImage(int width, int height);
  ~WristImage();
  // JPEG bytes of the wrist camera's view of `scene` (its links and objects as last updated);
  // `world` gives the scenario's cameras and the robot model. Throws std::runtime_error when the
  // renderer or the camera cannot be made.
  std::string jpeg(const world::World& world, const cell::WorldScene& scene, std::uint64_t seed);

 private:
  int width_, height_;
  std::unique_ptr<render::Renderer> renderer_;
  std::unique_ptr<cell::CellCamera> camera_;
};

}  // namespace ersa::train
