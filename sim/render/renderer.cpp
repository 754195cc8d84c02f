#include "render/renderer.hpp"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <opencv2/imgproc.hpp>

#include <emmintrin.h>

#include <algorithm>
#include <stdexcept>

namespace ersa::render {

struct Renderer::GpuMesh {
  std::shared_ptr<const MeshData> keep;  // holds the key's address stable while uploaded
  GLuint buffers[3] = {0, 0, 0};         // positions, normals, indices
  GLsizei index_count = 0;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // bounding sphere in the mesh frame
  double radius = 0.0;
};

namespace {

// The frustum's six planes (a, b, c, d) in eye coordinates from the projection (clip = P eye):
// a point is inside when row3 +- row_k is non-negative on it; normalised so that the value is a
// distance.
void frustum_planes(const Eigen::Matrix4d& P, Eigen::Matrix<double, 6, 4>& planes) {
  for (int k = 0; k < 3; ++k) {
    planes.row(2 * k) = P.row(3) + P.row(k);
    planes.row(2 * k + 1) = P.row(3) - P.row(k);
  }
  for (int i = 0; i < 6; ++i) {
    const double n = planes.row(i).head<3>().norm();
    if (n > 0) planes.row(i) /= n;
  }
}

}  // namespace

Renderer::Renderer(RendererConfig config) : config_(std::move(config)) {
  context_ = std::make_unique<GlContext>(640, 480);
}

Renderer::~Renderer() {
  if (!context_) return;
  context_->make_current(context_->width(), context_->height());
  for (auto& [key, m] : gpu_meshes_) glDeleteBuffers(3, m->buffers);
}

const Renderer::GpuMesh& Renderer::gpu_mesh(const std::shared_ptr<const MeshData>& mesh) {
  auto it = gpu_meshes_.find(mesh.get());
  if (it != gpu_meshes_.end()) return *it->second;
  auto g = std::make_unique<GpuMesh>();
  g->keep = mesh;
  glGenBuffers(3, g->buffers);
  glBindBuffer(GL_ARRAY_BUFFER, g->buffers[0]);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh->positions.size() * sizeof(Eigen::Vector3f)),
               mesh->positions.data(), GL_STATIC_DRAW);
  glBindBuffer(GL_ARRAY_BUFFER, g->buffers[1]);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh->normals.size() * sizeof(Eigen::Vector3f)),
               mesh->normals.data(), GL_STATIC_DRAW);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g->buffers[2]);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh->indices.size() * sizeof(std::uint32_t)),
               mesh->indices.data(), GL_STATIC_DRAW);
  g->index_count = static_cast<GLsizei>(mesh->indices.size());
  if (!mesh->positions.empty()) {
    Eigen::Vector3d lo = mesh->positions[0].cast<double>(), hi = lo;
    for (const auto& p : mesh->positions) {
      lo = lo.cwiseMin(p.cast<double>());
      hi = hi.cwiseMax(p.cast<double>());
    }
    g->centre = 0.5 * (lo + hi);
    for (const auto& p : mesh->positions) g->radius = std::max(g->radius, (p.cast<double>() - g->centre).norm());
  }
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
  return *gpu_meshes_.emplace(mesh.get(), std::move(g)).first->second;
}

void Renderer::begin_frame(const CameraIntrinsics& K, const Eigen::Isometry3d& X_world_camera, bool colour) {
  if (K.width <= 0 || K.height <= 0) throw std::invalid_argument("Renderer: camera size must be positive");
  context_->make_current(K.width, K.height);
  glViewport(0, 0, K.width, K.height);
  glDisable(GL_DITHER);
  glDisable(GL_CULL_FACE);  // meshes from files may have mixed winding; planes are one-sided
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glColorMask(colour, colour, colour, colour);
  const auto& bg = config_.background_rgb;
  glClearColor(bg.x(), bg.y(), bg.z(), 1.0f);
  glClearDepth(1.0);
  glClear(colour ? GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT : GL_DEPTH_BUFFER_BIT);  // a depth pass writes no colour

  const Eigen::Matrix4d P = gl_projection(K);
  glMatrixMode(GL_PROJECTION);
  glLoadMatrixd(P.data());
  glMatrixMode(GL_MODELVIEW);
  const Eigen::Matrix4d V = gl_view(X_world_camera);
  glLoadMatrixd(V.data());

  if (colour) {
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    glEnable(GL_NORMALIZE);  // scale is non-uniform; GL uses the inverse transpose, we renormalise
    glShadeModel(GL_SMOOTH);
    glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
    const float amb[4] = {config_.ambient, config_.ambient, config_.ambient, 1.0f};
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, amb);
    const float zero[4] = {0, 0, 0, 1};
    const float key[4] = {config_.key_intensity, config_.key_intensity, config_.key_intensity, 1.0f};
    glLightfv(GL_LIGHT0, GL_AMBIENT, zero);
    glLightfv(GL_LIGHT0, GL_DIFFUSE, key);
    glLightfv(GL_LIGHT0, GL_SPECULAR, zero);
    // A directional light's "position" is the direction towards it, transformed by the current
    // modelview (the view matrix here), so it stays fixed in the world.
    const Eigen::Vector3d to_light = -config_.key_light_direction_world.normalized();
    const float pos[4] = {static_cast<float>(to_light.x()), static_cast<float>(to_light.y()),
                          static_cast<float>(to_light.z()), 0.0f};
    glLightfv(GL_LIGHT0, GL_POSITION, pos);
    glEnable(GL_COLOR_MATERIAL);
    glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
    const float black[4] = {0, 0, 0, 1};
    glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, black);
    glMaterialfv(GL_FRONT_AND_BACK, GL_EMISSION, black);
  } else {
    glDisable(GL_LIGHTING);
  }
}

void Renderer::draw(const RenderScene& scene, const Eigen::Matrix4d& view, const Eigen::Matrix4d& projection, bool colour) {
  // Drawables wholly outside the frustum make no fragment: skipping them saves llvmpipe their
  // vertex work and leaves every pixel as it was (the test is conservative).
  Eigen::Matrix<double, 6, 4> planes;
  frustum_planes(projection, planes);
  glEnableClientState(GL_VERTEX_ARRAY);
  if (colour) glEnableClientState(GL_NORMAL_ARRAY);
  // Opaque first, then translucent ones in scene order without depth writes.
  bool culling = false;  // begin_frame leaves GL_CULL_FACE off
  for (int pass = 0; pass < 2; ++pass) {
    const bool translucent_pass = pass == 1;
    if (translucent_pass) {
      if (!colour) break;  // depth sees only opaque surfaces
      glEnable(GL_BLEND);
      glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
      glDepthMask(GL_FALSE);
    }
    for (const auto& d : scene.drawables) {
      const bool translucent = d.rgba.w() < 1.0f;
      if (translucent != translucent_pass) continue;
      const auto& mesh = scene.meshes().at(static_cast<std::size_t>(d.mesh));
      if (mesh->indices.empty()) continue;
      const GpuMesh& g = gpu_mesh(mesh);
      Eigen::Matrix4d M = view * d.X_world_drawable.matrix();
      M.block<4, 3>(0, 0) = M.block<4, 3>(0, 0) * d.scale.asDiagonal();
      {
        const Eigen::Vector4d c = M * g.centre.homogeneous();
        const double r = g.radius * d.scale.cwiseAbs().maxCoeff() * (1.0 + 1e-6) + 1e-6;
        bool outside = false;
        for (int i = 0; i < 6 && !outside; ++i) outside = planes.row(i).dot(c) < -r;
        if (outside) continue;
      }
      // Back faces of a closed opaque surface are hidden by its front faces: culling them leaves
      // every pixel as it was and halves the fragments of boxes seen from above (table top and
      // floor each cover the whole wrist view twice otherwise). A mirroring scale turns the
      // winding round: then its GL "front" faces are the hidden ones (glFrontFace stays CCW, as
      // two-sided lighting sees it without culling).
      const bool cull = config_.cull_closed_back_faces && mesh->closed && !translucent_pass;
      if (cull != culling) {
        if (cull) glEnable(GL_CULL_FACE);
        else glDisable(GL_CULL_FACE);
        culling = cull;
      }
      if (cull) glCullFace(d.scale.prod() < 0.0 ? GL_FRONT : GL_BACK);
      glLoadMatrixd(M.data());
      if (colour) glColor4f(d.rgba.x(), d.rgba.y(), d.rgba.z(), d.rgba.w());
      glBindBuffer(GL_ARRAY_BUFFER, g.buffers[0]);
      glVertexPointer(3, GL_FLOAT, 0, nullptr);
      if (colour) {
        glBindBuffer(GL_ARRAY_BUFFER, g.buffers[1]);
        glNormalPointer(GL_FLOAT, 0, nullptr);
      }
      glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.buffers[2]);
      glDrawElements(GL_TRIANGLES, g.index_count, GL_UNSIGNED_INT, nullptr);
    }
  }
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  glDepthMask(GL_TRUE);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
  glDisableClientState(GL_NORMAL_ARRAY);
  glDisableClientState(GL_VERTEX_ARRAY);
}

cv::Mat Renderer::render_colour(const RenderScene& scene, const CameraIntrinsics& K,
                                const Eigen::Isometry3d& X_world_camera) {
  cv::Mat bgr;
  render_colour(scene, K, X_world_camera, bgr);
  return bgr;
}

cv::Mat Renderer::render_depth(const RenderScene& scene, const CameraIntrinsics& K,
                               const Eigen::Isometry3d& X_world_camera) {
  cv::Mat depth;
  render_depth(scene, K, X_world_camera, depth);
  return depth;
}

void Renderer::render_colour(const RenderScene& scene, const CameraIntrinsics& K,
                             const Eigen::Isometry3d& X_world_camera, cv::Mat& bgr) {
  begin_frame(K, X_world_camera, true);
  draw(scene, gl_view(X_world_camera), gl_projection(K), true);
  glFinish();
  // OSMesa copies its frame into our RGBA buffer top row first (GlContext): one SIMD channel
  // shuffle straight into the caller's image.
  const cv::Mat rgba(K.height, K.width, CV_8UC4, const_cast<std::uint8_t*>(context_->colour_buffer()));
  bgr.create(K.height, K.width, CV_8UC3);
  cv::cvtColor(rgba, bgr, cv::COLOR_RGBA2BGR);
}

void Renderer::render_depth(const RenderScene& scene, const CameraIntrinsics& K,
                            const Eigen::Isometry3d& X_world_camera, cv::Mat& depth) {
  begin_frame(K, X_world_camera, false);
  draw(scene, gl_view(X_world_camera), gl_projection(K), false);
  // The depth buffer as it is stored (24-bit depth over 8-bit stencil): llvmpipe copies rows
  // instead of converting each value to float; the conversion below is Mesa's own
  // (float)(z24 * (1.0 / 0xffffff)), so d is the float glReadPixels(GL_FLOAT) returned.
  window_depth_.create(K.height, K.width, CV_32SC1);
  cv::Mat& window = window_depth_;
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, K.width, K.height, GL_DEPTH_STENCIL, GL_UNSIGNED_INT_24_8, window.data);
  depth.create(K.height, K.width, CV_32FC1);
  // Window depth d in [0, 1] -> NDC z = 2d - 1 -> optical z = 2 f n / (f + n - z_ndc (f - n)), in
  // double precision; d = 1 (nothing drawn) -> 0. Two pixels per SSE2 division: IEEE operations
  // round the same in vector and scalar form, so the bits are those of the scalar loop.
  const double n = K.near, f = K.far;
  const double a = 2.0 * f * n, b = f + n, c = f - n;
  const double unorm24 = 1.0 / static_cast<double>(0xffffff);
  const __m128d va = _mm_set1_pd(a), vb = _mm_set1_pd(b), vc = _mm_set1_pd(c), vs = _mm_set1_pd(unorm24);
  const __m128d two = _mm_set1_pd(2.0), one = _mm_set1_pd(1.0);
  const __m128 onef = _mm_set1_ps(1.0f);
  auto d_of = [&](std::uint32_t v) { return static_cast<float>(static_cast<double>(v >> 8) * unorm24); };
  for (int r = 0; r < K.height; ++r) {
    const auto* src = window.ptr<std::uint32_t>(K.height - 1 - r);  // GL rows are bottom-up
    float* dst = depth.ptr<float>(r);
    int col = 0;
    for (; col + 4 <= K.width; col += 4) {
      // z24 < 2^24: the shifted words are exact as signed ints and as doubles.
      const __m128i z4 = _mm_srli_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(src + col)), 8);
      const __m128d zl = _mm_mul_pd(_mm_cvtepi32_pd(z4), vs), zh = _mm_mul_pd(_mm_cvtepi32_pd(_mm_shuffle_epi32(z4, 0x0E)), vs);
      const __m128 d4 = _mm_movelh_ps(_mm_cvtpd_ps(zl), _mm_cvtpd_ps(zh));  // the float d
      const __m128d lo = _mm_cvtps_pd(d4), hi = _mm_cvtps_pd(_mm_movehl_ps(d4, d4));
      const __m128d zlo = _mm_div_pd(va, _mm_sub_pd(vb, _mm_mul_pd(_mm_sub_pd(_mm_mul_pd(two, lo), one), vc)));
      const __m128d zhi = _mm_div_pd(va, _mm_sub_pd(vb, _mm_mul_pd(_mm_sub_pd(_mm_mul_pd(two, hi), one), vc)));
      const __m128 out = _mm_movelh_ps(_mm_cvtpd_ps(zlo), _mm_cvtpd_ps(zhi));
      _mm_storeu_ps(dst + col, _mm_and_ps(out, _mm_cmplt_ps(d4, onef)));
    }
    for (; col < K.width; ++col) {
      const double d = d_of(src[col]);
      dst[col] = d >= 1.0 ? 0.0f : static_cast<float>(a / (b - (2.0 * d - 1.0) * c));
    }
  }
}

}  // namespace ersa::render
