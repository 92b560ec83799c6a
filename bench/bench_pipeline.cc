// Micro-benchmarks: triangle setup, whole frames by shading model, SIMD against the
// scalar reference. Run: build/release/bench/fastshade_microbench
#include <benchmark/benchmark.h>

#include <random>

#include "fastshade/fastshade.h"
#include "raster/setup.h"
#include "test_scenes.h"

namespace {

using namespace fastshade;

void BM_SetupTriangle(benchmark::State& state) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(0.0f, 1000.0f);
  std::vector<raster::ScreenVertex> v(3 * 1024);
  for (auto& p : v) p = {u(rng), u(rng), 0.5f, 1.0f, {0.1f, 0.2f, 0.3f}};
  raster::SetupOptions options;
  options.numPlanes = 3;
  raster::TriangleSetup out;
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(raster::SetupTriangle(&v[(i++ % 1024) * 3], 1920, 1080, options, &out));
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SetupTriangle);

// A 1920x1080 frame of the sphere-on-plane scene; arg 0: model, arg 1: scalar reference.
void BM_Frame(benchmark::State& state) {
  Scene scene = testing::SphereOnPlane(1920, 1080, ShadingModel(state.range(0)));
  scene.models[0].mesh = testing::UvSphere(128, 256, 0.8f);
  RenderOptions options;
  options.scalar_reference = state.range(1) != 0;
  RenderStats stats;
  for (auto _ : state) benchmark::DoNotOptimize(Render(scene, options, &stats));
  state.counters["Mpix/s"] = benchmark::Counter(double(stats.pixels_shaded) * state.iterations() / 1e6,
                                                benchmark::Counter::kIsRate);
  state.SetLabel(std::string(ToString(scene.shading.model)) + (options.scalar_reference ? " scalar" : " simd"));
}
BENCHMARK(BM_Frame)->ArgsProduct({{0, 1, 2}, {0, 1}})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
