// The Gouraud span kernels alone (METHODS.md §1, §3; no setup, binning, clear or resolve):
// one row of `length` pixels, depth test passing on every pixel, on the dispatched SIMD
// target, through the span shader each method's tile kernel runs. Arguments: the method's
// id in the registry (shade/methods.h: reference, increments, evenodd, lanes), span length.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <string>

#include "hwy/aligned_allocator.h"
#include "raster/setup.h"
#include "shade/gouraud_fixed.h"
#include "shade/methods.h"

namespace {

using fastshade::shade::Method;

void BM_GouraudSpan(benchmark::State& state) {
  const Method method = Method(state.range(0));
  const int length = int(state.range(1));
  auto color = hwy::AllocateAligned<uint32_t>(length + 64);
  auto depth = hwy::AllocateAligned<float>(length + 64);
  fastshade::raster::TriangleSetup tri{};
  tri.depth = {0.5f, -1e-7f, 0};
  for (int k = 0; k < 3; ++k) tri.planes[k] = {0.1f * k, 0.8f / float(length), 0};
  for (auto _ : state) {
    std::fill_n(depth.get(), length + 64, 1.0f);  // every pixel passes: all of it is shaded
    benchmark::DoNotOptimize(fastshade::shade::ShadeGouraudSpan(method, tri, 0, 0, length, color.get(), depth.get()));
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * length);
  state.SetLabel(std::string(fastshade::shade::Info(method).name));
}
BENCHMARK(BM_GouraudSpan)
    ->ArgsProduct({{int(Method::kGouraudReference), int(Method::kIncrements), int(Method::kEvenOdd), int(Method::kLanes)},
                   {8, 64, 4096}});

}  // namespace
