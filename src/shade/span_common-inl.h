// Per-target helpers shared by the span shaders: plane evaluation on whole vectors,
// packing intensities to RGBA8, and the one depth-tested vector loop every span shader
// writes its pixels through. Highway "-inl.h" idiom: re-included once per target.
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

// A row's values of the three attribute planes and, with perspective, of the 1/w plane.
struct AttributeRow {
  float a[3];
  float q;
};
template <bool kPerspective>
HWY_INLINE AttributeRow BeginAttributeRow(const raster::TriangleSetup& tri, int dy) {
  return {{tri.planes[0].Row(dy), tri.planes[1].Row(dy), tri.planes[2].Row(dy)},
          kPerspective ? tri.planes[3].Row(dy) : 1.0f};
}

// The three interpolated attributes of the vector at dx. Scalar meaning, per lane:
//   a_k = planes[k].At(row.a[k], dx), divided by planes[3].At(row.q, dx) with perspective.
template <bool kPerspective>
HWY_INLINE void EvalAttributes(const raster::TriangleSetup& tri, const AttributeRow& row, VF dx, VF* a0, VF* a1,
                               VF* a2) {
  const raster::Plane* p = tri.planes;
  *a0 = EvalPlane(row.a[0], p[0].ax, dx);
  *a1 = EvalPlane(row.a[1], p[1].ax, dx);
  *a2 = EvalPlane(row.a[2], p[2].ax, dx);
  if constexpr (kPerspective) {
    const VF q = EvalPlane(row.q, p[3].ax, dx);
    *a0 = hn::Div(*a0, q);
    *a1 = hn::Div(*a1, q);
    *a2 = hn::Div(*a2, q);
  }
}

// The depth test of the vector of pixels at x = xa + lane (xa aligned to the vector) of a
// span given by lo = x0 − 1 and hi = x1 in every lane, and the stores of its visible
// lanes; color(dx) gives their colours (dx = x − tri.ox) and is called only when a lane is
// visible. Returns the lanes written. Scalar meaning, per pixel x of the vector in [x0, x1):
//   z = depth plane; if (z < depth[x]) { depth[x] = z; color[x] = color(x); }
template <class ColorFn>
HWY_INLINE size_t DepthTestAndStore(const raster::TriangleSetup& tri, float zRow, int xa, hn::Vec<DI> lo,
                                    hn::Vec<DI> hi, ColorFn&& color, uint32_t* HWY_RESTRICT colorRow,
                                    float* HWY_RESTRICT depthRow) {
  const DF df;
  const DI di;
  const DU du;
  const auto x = hn::Add(hn::Set(di, xa), hn::Iota(di, 0));
  const auto inSpan = hn::And(hn::Gt(x, lo), hn::Lt(x, hi));
  const VF dx = hn::ConvertTo(df, hn::Sub(x, hn::Set(di, tri.ox)));
  const VF z = EvalPlane(zRow, tri.depth.ax, dx);
  const auto visible = hn::And(hn::RebindMask(df, inSpan), hn::Lt(z, hn::Load(df, depthRow + xa)));
  if (hn::AllFalse(df, visible)) return 0;
  hn::BlendedStore(z, visible, df, depthRow + xa);
  hn::BlendedStore(color(dx), hn::RebindMask(du, visible), du, colorRow + xa);
  return hn::CountTrue(df, visible);
}

// The pixels [x0, x1) of a row, whole vectors from the aligned x below x0 to one past x1
// (the rows are padded to whole tiles, so no scalar tail), lanes outside the span masked:
// DepthTestAndStore for each vector in order. advance(xa) is called after every vector,
// visible or not, so stateful shaders (a recurrence) stay in step.
template <class ColorFn, class AdvanceFn>
HWY_INLINE uint64_t ShadeSpanVectors(const raster::TriangleSetup& tri, float zRow, int x0, int x1,
                                     uint32_t* HWY_RESTRICT colorRow, float* HWY_RESTRICT depthRow, ColorFn&& color,
                                     AdvanceFn&& advance) {
  const DI di;
  const int N = int(hn::Lanes(di));
  const auto lo = hn::Set(di, x0 - 1), hi = hn::Set(di, x1);
  uint64_t shaded = 0;
  for (int xa = x0 & ~(N - 1); xa < x1; xa += N) {
    shaded += DepthTestAndStore(tri, zRow, xa, lo, hi, color, colorRow, depthRow);
    advance(xa);
  }
  return shaded;
}

}  // namespace fastshade::shade::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // FASTSHADE_SHADE_SPAN_COMMON_INL_H_
