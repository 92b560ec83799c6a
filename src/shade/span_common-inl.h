// Per-target helpers shared by the span shaders: plane evaluation on whole vectors and
// packing intensities to RGBA8. Highway "-inl.h" idiom: re-included once per target.
#if defined(FASTSHADE_SHADE_SPAN_COMMON_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef FASTSHADE_SHADE_SPAN_COMMON_INL_H_
#undef FASTSHADE_SHADE_SPAN_COMMON_INL_H_
#else
#define FASTSHADE_SHADE_SPAN_COMMON_INL_H_
#endif

#include "hwy/highway.h"
#include "raster/setup.h"

HWY_BEFORE_NAMESPACE();
namespace fastshade::shade::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using DF = hn::ScalableTag<float>;
using DI = hn::RebindToSigned<DF>;
using DU = hn::RebindToUnsigned<DF>;
using VF = hn::Vec<DF>;
using VU = hn::Vec<DU>;

// Scalar meaning: plane.At(row, dx) = row + ax * float(dx), lane by lane.
HWY_INLINE VF EvalPlane(float row, float ax, VF dx) {
  const DF df;
  return hn::Add(hn::Set(df, row), hn::Mul(hn::Set(df, ax), dx));
}

// Scalar meaning: ToByte(v) = nearbyint(ClampUnit(v) * 255) (ties to even), where
// ClampUnit(v) = v > 0 ? min(v, 1) : 0, so NaN gives 0 on every target.
HWY_INLINE hn::Vec<DI> ToBytes(VF v) {
  const DF df;
  const VF clamped = hn::Min(hn::IfThenElseZero(hn::Gt(v, hn::Zero(df)), v), hn::Set(df, 1.0f));
  return hn::NearestInt(hn::Mul(clamped, hn::Set(df, 255.0f)));
}

// Scalar meaning: PackColor(r, g, b) = r | g << 8 | b << 16 | 0xFF << 24.
HWY_INLINE VU PackColor(VF r, VF g, VF b) {
  const DU du;
  const VU ur = hn::BitCast(du, ToBytes(r));
  const VU ug = hn::ShiftLeft<8>(hn::BitCast(du, ToBytes(g)));
  const VU ub = hn::ShiftLeft<16>(hn::BitCast(du, ToBytes(b)));
  return hn::Or(hn::Or(ur, ug), hn::Or(ub, hn::Set(du, 0xFF000000u)));
}

}  // namespace fastshade::shade::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // FASTSHADE_SHADE_SPAN_COMMON_INL_H_
