// ms per frame, colour + depth, D435 intrinsics, for a scene of about 20k triangles.
#include "render/depth_model.hpp"
#include "render/renderer.hpp"

#include <benchmark/benchmark.h>

using namespace ersa::render;

namespace {

RenderScene bench_scene() {
  RenderScene s;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.5, 0.0, -0.02);
  s.add(Primitive::Box, {0.85f, 0.8f, 0.7f, 1.0f}, X, {1.2, 1.0, 0.04});
  const MeshId sphere = s.add_mesh(unit_sphere(32, 16));  // ~960 triangles each
  for (int i = 0; i < 20; ++i) {
    X.translation() = Eigen::Vector3d(0.3 + 0.1 * (i % 5), -0.2 + 0.1 * (i / 5), 0.03);
    s.add(sphere, {0.2f + 0.03f * i, 0.3f, 0.8f, 1.0f}, X, {0.06, 0.06, 0.06});
  }
  for (int i = 0; i < 6; ++i) {
    X.translation() = Eigen::Vector3d(0.35 + 0.05 * i, 0.3, 0.03);
    s.add(Primitive::Cylinder, {0.8f, 0.1f, 0.1f, 1.0f}, X, {0.04, 0.04, 0.06});
  }
  return s;
}

void run(benchmark::State& state, const CameraIntrinsics& Kc, const CameraIntrinsics& Kd, bool noise) {
  Renderer r;
  const RenderScene s = bench_scene();
  const Eigen::Isometry3d X = look_at({0.9, 0.4, 0.6}, {0.5, 0.0, 0.0});
  std::uint64_t seed = 1;
  cv::Mat c, d;
  for (auto _ : state) {
    r.render_colour(s, Kc, X, c);
    r.render_depth(s, Kd, X, d);
    if (noise) d = apply_d435_depth_model(d, Kd.fx, seed++);
    benchmark::DoNotOptimize(c.data);
    benchmark::DoNotOptimize(d.data);
  }
  state.counters["triangles"] = static_cast<double>(s.triangle_count());
}

void BM_ColourDepth640(benchmark::State& s) { run(s, d435_colour_640x480(), d435_depth_640x480(), false); }
void BM_ColourDepth1280(benchmark::State& s) { run(s, d435_colour_1280x720(), d435_depth_1280x720(), false); }
void BM_ColourDepthNoise640(benchmark::State& s) { run(s, d435_colour_640x480(), d435_depth_640x480(), true); }
// One pass alone: the colour pass (draw, read-back, BGR conversion) or the depth pass (draw,
// read-back, linearisation).
void pass(benchmark::State& state, bool colour, bool empty = false) {
  Renderer r;
  const RenderScene s = empty ? RenderScene() : bench_scene();
  const Eigen::Isometry3d X = look_at({0.9, 0.4, 0.6}, {0.5, 0.0, 0.0});
  const CameraIntrinsics Kc = d435_colour_640x480(), Kd = d435_depth_640x480();
  cv::Mat img;
  for (auto _ : state) {
    if (colour) r.render_colour(s, Kc, X, img);
    else r.render_depth(s, Kd, X, img);
    benchmark::DoNotOptimize(img.data);
  }
}
void BM_Colour640(benchmark::State& s) { pass(s, true); }
void BM_Depth640(benchmark::State& s) { pass(s, false); }
void BM_EmptyColour640(benchmark::State& s) { pass(s, true, true); }
void BM_EmptyDepth640(benchmark::State& s) { pass(s, false, true); }

// The noise model alone on an ideal 640x480 depth image of the bench scene (every pixel valid).
void BM_D435Noise640(benchmark::State& state) {
  Renderer r;
  const CameraIntrinsics Kd = d435_depth_640x480();
  RenderScene s;
  s.add(Primitive::Plane, {1, 1, 1, 1}, Eigen::Isometry3d::Identity(), {20.0, 20.0, 1.0});
  const cv::Mat ideal = r.render_depth(s, Kd, look_at({0.0, 0.0, 0.5}, {0.0, 0.0, 0.0}, Eigen::Vector3d::UnitX()));
  cv::Mat out;
  std::uint64_t seed = 1;
  for (auto _ : state) {
    apply_d435_depth_model(ideal, Kd.fx, seed++, {}, out);
    benchmark::DoNotOptimize(out.data);
  }
  state.counters["valid_px"] = static_cast<double>(cv::countNonZero(ideal));
}
void BM_ContextCreation(benchmark::State& state) {
  for (auto _ : state) {
    Renderer r;
    benchmark::DoNotOptimize(&r);
  }
}

}  // namespace

BENCHMARK(BM_ColourDepth640)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK(BM_ColourDepth1280)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK(BM_ColourDepthNoise640)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK(BM_Colour640)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK(BM_Depth640)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK(BM_EmptyColour640)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK(BM_EmptyDepth640)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK(BM_D435Noise640)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK(BM_ContextCreation)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK_MAIN();
