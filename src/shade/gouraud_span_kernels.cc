// The Gouraud span test hook of shade/gouraud_fixed.h: one span of any length through the
// span shader the method's tile kernel runs, dispatched like the tile workers; and the
// process-wide Sierpinski counters.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "shade/gouraud_span_kernels.cc"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"
#include "shade/gouraud-inl.h"
#include "shade/gouraud_steps-inl.h"

HWY_BEFORE_NAMESPACE();
namespace fastshade::shade::HWY_NAMESPACE {

template <class SpanShader>
uint64_t ShadeOneSpan(SpanShader&& shader, const raster::TriangleSetup& tri, int y, int x0, int x1, uint32_t* color,
                      float* depth) {
  shader.BeginTriangle(tri, raster::TileRect{x0, y, x1, y + 1});
  return shader.ShadeSpan(y, x0, x1, color, depth);
}

uint64_t ShadeGouraudSpanKernel(Method method, const raster::TriangleSetup& tri, int y, int x0, int x1, uint32_t* color,
                                float* depth) {
  switch (method) {
    case Method::kIncrements:
      return ShadeOneSpan(GouraudStepShaderOf<Method::kIncrements>(), tri, y, x0, x1, color, depth);
    case Method::kEvenOdd:
      return ShadeOneSpan(GouraudStepShaderOf<Method::kEvenOdd>(), tri, y, x0, x1, color, depth);
    case Method::kLanes:
    case Method::kSierpinski:  // a triangle method; its spans are lanes'
      return ShadeOneSpan(GouraudStepShaderOf<Method::kLanes>(), tri, y, x0, x1, color, depth);
    default:
      return ShadeOneSpan(PerPixel<GouraudShader<false>>(), tri, y, x0, x1, color, depth);
  }
}

}  // namespace fastshade::shade::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace fastshade::shade {

HWY_EXPORT(ShadeGouraudSpanKernel);

uint64_t ShadeGouraudSpan(Method method, const raster::TriangleSetup& tri, int y, int x0, int x1, uint32_t* color,
                          float* depth) {
  return HWY_DYNAMIC_DISPATCH(ShadeGouraudSpanKernel)(method, tri, y, x0, x1, color, depth);
}

SierpinskiCounters& GetSierpinskiCounters() {
  static SierpinskiCounters counters;
  return counters;
}

}  // namespace fastshade::shade
#endif  // HWY_ONCE
