// The specular evaluators on arrays, dispatched to the best SIMD target: what the tests
// compare with the scalar forms and what `fastshade brdf` times.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "shade/specular_simd.cc"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"
#include "shade/specular-inl.h"

HWY_BEFORE_NAMESPACE();
namespace fastshade::shade::HWY_NAMESPACE {

template <SpecularKind kKind>
void EvalArray(const SpecularEval& e, const float* HWY_RESTRICT t, float* HWY_RESTRICT out, size_t count) {
  const DF df;
  const size_t N = hn::Lanes(df);
  size_t i = 0;
  for (; i + N <= count; i += N) hn::StoreU(EvalSpecularV<kKind>(e, hn::LoadU(df, t + i)), df, out + i);
  if (i < count) {
    HWY_ALIGN float in[64] = {};  // more than any vector's lanes
    HWY_ALIGN float res[64];
    for (size_t j = i; j < count; ++j) in[j - i] = t[j];
    hn::Store(EvalSpecularV<kKind>(e, hn::Load(df, in)), df, res);
    for (size_t j = i; j < count; ++j) out[j] = res[j - i];
  }
}

void EvalSpecularArrayKernel(const SpecularEval& e, const float* t, float* out, size_t count) {
  WithSpecularKind(e.kind, [&](auto kind) { EvalArray<decltype(kind)::value>(e, t, out, count); });
}

// γ = acos(t) alone: what cosk pays for the angle (fastshade brdf times it).
void AcosArrayKernel(const float* HWY_RESTRICT t, float* HWY_RESTRICT out, size_t count) {
  const DF df;
  const size_t N = hn::Lanes(df);
  for (size_t i = 0; i + N <= count; i += N) hn::StoreU(hn::Acos(df, hn::LoadU(df, t + i)), df, out + i);
}

}  // namespace fastshade::shade::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace fastshade::shade {

HWY_EXPORT(EvalSpecularArrayKernel);
HWY_EXPORT(AcosArrayKernel);

void EvalSpecularSimd(const SpecularEval& e, const float* t, float* out, size_t count) {
  HWY_DYNAMIC_DISPATCH(EvalSpecularArrayKernel)(e, t, out, count);
}

void AcosSimd(const float* t, float* out, size_t count) { HWY_DYNAMIC_DISPATCH(AcosArrayKernel)(t, out, count); }

}  // namespace fastshade::shade
#endif  // HWY_ONCE
