#include "render/context.hpp"

#include <GL/osmesa.h>
#include <GL/gl.h>

#include <cstdlib>
#include <stdexcept>
#include <string>

namespace ersa::render {
namespace {

void fix_llvmpipe_threads() {
  // overwrite = 0: a value the user set wins; otherwise pin it before llvmpipe reads it.
  setenv("LP_NUM_THREADS", std::to_string(kDefaultLpNumThreads).c_str(), 0);
}

}  // namespace

GlContext::GlContext(int width, int height) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("GlContext: size must be positive");
  fix_llvmpipe_threads();
  ctx_ = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!ctx_) throw std::runtime_error("GlContext: OSMesaCreateContextExt failed");
  make_current(width, height);
}

GlContext::~GlContext() {
  if (ctx_) OSMesaDestroyContext(static_cast<OSMesaContext>(ctx_));
}

void GlContext::make_current(int width, int height) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("GlContext::make_current: size must be positive");
  const std::size_t need = static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4;
  if (buffer_.size() < need) buffer_.resize(need);
  if (!OSMesaMakeCurrent(static_cast<OSMesaContext>(ctx_), buffer_.data(), GL_UNSIGNED_BYTE, width, height))
    throw std::runtime_error("GlContext: OSMesaMakeCurrent failed for " + std::to_string(width) + "x" +
                             std::to_string(height));
  // Row 0 of our buffer is the image's top row (OSMesa flips while it copies its frame into the
  // buffer), so no flip is needed at read-back.
  OSMesaPixelStore(OSMESA_Y_UP, 0);
  width_ = width;
  height_ = height;
}

std::string GlContext::renderer_string() const {
  const auto* s = glGetString(GL_RENDERER);
  return s ? reinterpret_cast<const char*>(s) : "";
}

std::string GlContext::version_string() const {
  const auto* s = glGetString(GL_VERSION);
  return s ? reinterpret_cast<const char*>(s) : "";
}

}  // namespace ersa::render
