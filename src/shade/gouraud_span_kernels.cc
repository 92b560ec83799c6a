// The Gouraud span kernels on one span of any length, dispatched like the tile worker (the
// test hook of shade/gouraud_method.h), and the process-wide Sierpinski counters.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "shade/gouraud_span_kernels.cc"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"
#include "shade/gouraud-inl.h"
#include "shade/gouraud_steps-inl.h"

HWY_BEFORE_NAMESPACE();
namespace fastshade::shade::HWY_NAMESPACE {

uint64_t ShadeGouraudSpanKernel(GouraudMethod method, const raster::TriangleSetup& tri, int y, int x0, int x1,
                                uint32_t* color, float* depth) {
  switch (method) {
    case GouraudMethod::kReference:
    case GouraudMethod::kHighlight: {
      // ShadeSpan's loop (src/render/tile_worker.cc) with the reference shader.
      const DF df;
      const DI di;
      const DU du;
      const int N = int(hn::Lanes(df));
      GouraudShader<false> shader;
      shader.BeginTriangle(tri);
      const int dy = y - tri.oy;
      const float zRow = tri.depth.Row(dy);
      const auto row = shader.BeginRow(tri, dy);
      const auto lo = hn::Set(di, x0 - 1), hi = hn::Set(di, x1);
      uint64_t shaded = 0;
      for (int xa = x0 & ~(N - 1); xa < x1; xa += N) {
        const auto x = hn::Add(hn::Set(di, xa), hn::Iota(di, 0));
        const auto inSpan = hn::And(hn::Gt(x, lo), hn::Lt(x, hi));
        const VF dx = hn::ConvertTo(df, hn::Sub(x, hn::Set(di, tri.ox)));
        const VF z = EvalPlane(zRow, tri.depth.ax, dx);
        const auto visible = hn::And(hn::RebindMask(df, inSpan), hn::Lt(z, hn::Load(df, depth + xa)));
        if (hn::AllFalse(df, visible)) continue;
        hn::BlendedStore(z, visible, df, depth + xa);
        hn::BlendedStore(shader.Shade(row, dx), hn::RebindMask(du, visible), du, color + xa);
        shaded += hn::CountTrue(df, visible);
      }
      return shaded;
    }
    case GouraudMethod::kIncrements: {
      GouraudStepShader<1> s;
      s.BeginTriangle(tri);
      return s.ShadeSpan(y, x0, x1, color, depth);
    }
    case GouraudMethod::kEvenOdd: {
      GouraudStepShader<2> s;
      s.BeginTriangle(tri);
      return s.ShadeSpan(y, x0, x1, color, depth);
    }
    case GouraudMethod::kLanes:
    case GouraudMethod::kSierpinski: {
      GouraudStepShader<0> s;
      s.BeginTriangle(tri);
      return s.ShadeSpan(y, x0, x1, color, depth);
    }
  }
  return 0;
}

}  // namespace fastshade::shade::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace fastshade::shade {

HWY_EXPORT(ShadeGouraudSpanKernel);

uint64_t ShadeGouraudSpan(GouraudMethod method, const raster::TriangleSetup& tri, int y, int x0, int x1,
                          uint32_t* color, float* depth) {
  return HWY_DYNAMIC_DISPATCH(ShadeGouraudSpanKernel)(method, tri, y, x0, x1, color, depth);
}

SierpinskiCounters& GetSierpinskiCounters() {
  static SierpinskiCounters counters;
  return counters;
}

}  // namespace fastshade::shade
#endif  // HWY_ONCE
