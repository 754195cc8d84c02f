// ms per detection on a rendered 640x480 D435 frame: one cube and one cylinder in the
// arrival rectangle, seen from the observation height.
#include "perception/detector.hpp"
#include "render/depth_model.hpp"
#include "render/renderer.hpp"
#include "../tests/support/synthetic_study_cell.hpp"

#include <benchmark/benchmark.h>

using namespace ersa::perception;
using namespace ersa::render;

namespace {

using ersa::testing::at;

void BM_DetectTwoObjects(benchmark::State& state) {
  Renderer r;
  RenderScene s;
  s.add(Primitive::Box, {0.75f, 0.70f, 0.62f, 1.0f}, at(0.3, -0.05, -0.025), {1.0, 1.2, 0.05});
  s.add(Primitive::Box, {0.10f, 0.20f, 0.90f, 1.0f}, at(0.50, 0.02, 0.02, 0.3), {0.04, 0.04, 0.04});
  s.add(Primitive::Cylinder, {0.85f, 0.10f, 0.10f, 1.0f}, at(0.50, 0.09, 0.03), {0.04, 0.04, 0.06});
  const RgbdFrame f = ersa::testing::capture_d435(r, s, look_at({0.5, 0.05, 0.45}, {0.5, 0.05, 0.0}, Eigen::Vector3d::UnitX()), 1);
  const ObjectDatabase db = study_object_database();
  std::size_t n = 0;
  for (auto _ : state) {
    const auto res = detect_objects(f, db);
    n = res.detections.size();
    benchmark::DoNotOptimize(n);
  }
  state.counters["detections"] = static_cast<double>(n);
}

}  // namespace

BENCHMARK(BM_DetectTwoObjects)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK_MAIN();
