// An off-screen OpenGL context (OSMesa, llvmpipe) owned with RAII.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace ersa::render {

// llvmpipe's thread count used when the user has not set LP_NUM_THREADS. llvmpipe reads the
// variable once, when the first context of the process is created: it is fixed for reproducible
// pixels (docs/rendering.md).
inline constexpr int kDefaultLpNumThreads = 2;

class GlContext {
 public:
  // Creates a GL compatibility context (OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0)) and makes
  // it current with a width x height colour buffer. Throws std::runtime_error on failure.
  GlContext(int width, int height);
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  // Makes this context current on the calling thread with a colour buffer of the given size
  // (the buffer is resized when needed). Each render call does this, so several contexts can
  // share one thread.
  void make_current(int width, int height);

  int width() const { return width_; }
  int height() const { return height_; }
  std::string renderer_string() const;  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  std::string version_string() const;   // GL_VERSION
  // The RGBA colour buffer GL draws into, top row first (OSMESA_Y_UP = 0; valid after glFinish()).
  const std::uint8_t* colour_buffer() const { return buffer_.data(); }

 private:
  void* ctx_ = nullptr;  // OSMesaContext, kept opaque so users need no GL headers
  std::vector<std::uint8_t> buffer_;
  int width_ = 0;
  int height_ = 0;
};

}  // namespace ersa::render
