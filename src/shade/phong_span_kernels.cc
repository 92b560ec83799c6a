// Test hook of the slerp recurrence (phong_blocks.h): the SIMD SlerpRecurrence of
// phong_methods-inl.h run over one run of any length, dispatched like the tile worker.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "shade/phong_span_kernels.cc"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"
#include "shade/phong_methods-inl.h"

HWY_BEFORE_NAMESPACE();
namespace fastshade::shade::HWY_NAMESPACE {

void SlerpRecurrenceDotsKernel(const PhongEnd& a, const PhongEnd& b, const FrameLight& light, int reseed,
                               float* ndl, float* ndh) {
  const DF df;
  const int N = int(hn::Lanes(df));
  SlerpRecurrence rec(a, b, &light, 1, reseed);
  // Vectors from the aligned x at or below a.x to b.x inclusive, as a span of the renderer.
  const int x0 = a.x & ~(N - 1);
  rec.Seed(x0);
  for (int xa = x0; xa <= b.x; xa += N) {
    hn::StoreU(rec.NdotL(0), df, ndl + (xa - x0));
    hn::StoreU(rec.NdotH(0), df, ndh + (xa - x0));
    rec.Advance(xa);
  }
}

}  // namespace fastshade::shade::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace fastshade::shade {

HWY_EXPORT(SlerpRecurrenceDotsKernel);

void SlerpRecurrenceDots(const PhongEnd& a, const PhongEnd& b, const FrameLight& light, int reseed, float* ndl,
                         float* ndh) {
  HWY_DYNAMIC_DISPATCH(SlerpRecurrenceDotsKernel)(a, b, light, reseed, ndl, ndh);
}

}  // namespace fastshade::shade
#endif  // HWY_ONCE
