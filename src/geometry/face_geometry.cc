// ComputeFaceGeometry on whole vectors of double lanes (8 triangles on AVX-512), op for
// op the scalar FaceGeometryOf of face_geometry.h: the same mesh on every target. The
// corners are gathered by scalar loads (three indices per triangle) into lane arrays; a
// short last vector is padded with zero corners (degenerate: their lanes are dropped).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "geometry/face_geometry.cc"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"

#include <algorithm>
#include <cfloat>

#include "geometry/face_geometry.h"

HWY_BEFORE_NAMESPACE();
namespace fastshade::geometry::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// CornerAngle(y, x), lane by lane; each select is one `?:` of the scalar form.
template <class D, class V = hn::Vec<D>>
V CornerAngleV(D d, V y, V x) {
  using namespace angle;
  const V ax = hn::Abs(x);
  const auto big = hn::Gt(y, hn::Mul(hn::Set(d, kTan3Pi8), ax));
  const auto mid = hn::Gt(y, hn::Mul(hn::Set(d, 0.66), ax));
  const V num = hn::IfThenElse(big, hn::Neg(ax), hn::IfThenElse(mid, hn::Sub(y, ax), y));
  const V den = hn::IfThenElse(big, y, hn::IfThenElse(mid, hn::Add(y, ax), ax));
  const V t = hn::Div(num, den);
  const V z = hn::Mul(t, t);
  V p = hn::Set(d, kP[0]);
  for (int i = 1; i < 5; ++i) p = hn::Add(hn::Mul(p, z), hn::Set(d, kP[i]));
  V q = hn::Add(z, hn::Set(d, kQ[0]));
  for (int i = 1; i < 5; ++i) q = hn::Add(hn::Mul(q, z), hn::Set(d, kQ[i]));
  const V w = hn::Add(hn::Mul(t, hn::Div(hn::Mul(z, p), q)), t);
  const V base =
      hn::IfThenElse(big, hn::Set(d, kPi2), hn::IfThenElse(mid, hn::Set(d, kPi4), hn::Zero(d)));
  const V more = hn::IfThenElse(big, hn::Set(d, kMoreBits),
                                hn::IfThenElse(mid, hn::Set(d, 0.5 * kMoreBits), hn::Zero(d)));
  const V a = hn::Add(base, hn::Add(w, more));
  return hn::IfThenElse(hn::Lt(x, hn::Zero(d)), hn::Sub(hn::Set(d, kPi), a), a);
}

void ComputeFaceGeometryKernel(const Vec3* HWY_RESTRICT positions,
                               const uint32_t* HWY_RESTRICT indices, size_t count,
                               FaceGeometry* HWY_RESTRICT out) {
  const hn::ScalableTag<double> d;
  using V = hn::Vec<decltype(d)>;
  constexpr size_t kMaxLanes = HWY_MAX_BYTES / sizeof(double);
  const size_t N = hn::Lanes(d);
  HWY_ALIGN double corner[3][3][kMaxLanes];  // [corner][axis][lane]
  HWY_ALIGN double result[7][kMaxLanes];     // normal x, y, z, len, angle 0..2
  for (size_t t0 = 0; t0 < count; t0 += N) {
    const size_t lanes = std::min(N, count - t0);
    for (size_t i = 0; i < N; ++i) {
      for (int k = 0; k < 3; ++k) {
        const Vec3 v = i < lanes ? positions[indices[3 * (t0 + i) + k]] : Vec3();
        corner[k][0][i] = v.x, corner[k][1][i] = v.y, corner[k][2][i] = v.z;
      }
    }
    V p[3][3];
    for (int k = 0; k < 3; ++k) {
      for (int a = 0; a < 3; ++a) p[k][a] = hn::Load(d, corner[k][a]);
    }
    V e1[3], e2[3];
    for (int a = 0; a < 3; ++a) e1[a] = hn::Sub(p[1][a], p[0][a]), e2[a] = hn::Sub(p[2][a], p[0][a]);
    const V n[3] = {hn::Sub(hn::Mul(e1[1], e2[2]), hn::Mul(e1[2], e2[1])),
                    hn::Sub(hn::Mul(e1[2], e2[0]), hn::Mul(e1[0], e2[2])),
                    hn::Sub(hn::Mul(e1[0], e2[1]), hn::Mul(e1[1], e2[0]))};
    const V len =
        hn::Sqrt(hn::Add(hn::Add(hn::Mul(n[0], n[0]), hn::Mul(n[1], n[1])), hn::Mul(n[2], n[2])));
    for (int a = 0; a < 3; ++a) hn::Store(hn::Div(n[a], len), d, result[a]);
    hn::Store(len, d, result[3]);
    for (int k = 0; k < 3; ++k) {
      const V* pa = p[k];
      const V* pb = p[(k + 1) % 3];
      const V* pc = p[(k + 2) % 3];
      const V dot = hn::Add(hn::Add(hn::Mul(hn::Sub(pb[0], pa[0]), hn::Sub(pc[0], pa[0])),
                                    hn::Mul(hn::Sub(pb[1], pa[1]), hn::Sub(pc[1], pa[1]))),
                            hn::Mul(hn::Sub(pb[2], pa[2]), hn::Sub(pc[2], pa[2])));
      hn::Store(CornerAngleV(d, len, dot), d, result[4 + k]);
    }
    for (size_t i = 0; i < lanes; ++i) {
      FaceGeometry& face = out[t0 + i];
      // Scalar: if (!(len > 0.0) || !std::isfinite(len)) the face stays zero.
      if (!(result[3][i] > 0.0 && result[3][i] <= DBL_MAX)) {
        face = FaceGeometry();
        continue;
      }
      face.normal = Vec3(static_cast<float>(result[0][i]), static_cast<float>(result[1][i]),
                         static_cast<float>(result[2][i]));
      for (int k = 0; k < 3; ++k) face.weight[k] = static_cast<float>(result[4 + k][i]);
    }
  }
}

}  // namespace fastshade::geometry::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace fastshade::geometry {

HWY_EXPORT(ComputeFaceGeometryKernel);

void ComputeFaceGeometry(const Vec3* positions, const uint32_t* indices, size_t count,
                         FaceGeometry* out) {
  HWY_DYNAMIC_DISPATCH(ComputeFaceGeometryKernel)(positions, indices, count, out);
}

}  // namespace fastshade::geometry
#endif  // HWY_ONCE
