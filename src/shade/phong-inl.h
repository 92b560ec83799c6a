// Phong shading, method "exact": the world normal interpolated linearly in screen space,
// normalized per pixel with an exact square root and division, the full Blinn-Phong
// model per pixel. The specular power is the evaluator kSpecular of specular-inl.h
// (exact: pow evaluated as exp(n·log(x))), with each material's constants.
#if defined(FASTSHADE_SHADE_PHONG_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef FASTSHADE_SHADE_PHONG_INL_H_
#undef FASTSHADE_SHADE_PHONG_INL_H_
#else
#define FASTSHADE_SHADE_PHONG_INL_H_
#endif

#include "shade/lighting.h"
#include "shade/span_common-inl.h"
#include "shade/specular-inl.h"

HWY_BEFORE_NAMESPACE();
namespace fastshade::shade::HWY_NAMESPACE {

template <bool kPerspective, SpecularKind kSpecular = SpecularKind::kExact>
class PhongShader {
 public:
  struct Row {
    float nx, ny, nz, q;
  };
  PhongShader(const FrameMaterial* materials, const FrameLight* lights, int numLights)
      : materials_(materials), lights_(lights), numLights_(numLights) {}

  void BeginTriangle(const raster::TriangleSetup& tri) {
    tri_ = &tri;
    material_ = &materials_[tri.material];
  }
  Row BeginRow(const raster::TriangleSetup& tri, int dy) const {
    return {tri.planes[0].Row(dy), tri.planes[1].Row(dy), tri.planes[2].Row(dy),
            kPerspective ? tri.planes[3].Row(dy) : 1.0f};
  }
  VU Shade(const Row& row, VF dx) const {
    const DF df;
    const raster::Plane* p = tri_->planes;
    VF nx = EvalPlane(row.nx, p[0].ax, dx);
    VF ny = EvalPlane(row.ny, p[1].ax, dx);
    VF nz = EvalPlane(row.nz, p[2].ax, dx);
    if constexpr (kPerspective) {
      const VF q = EvalPlane(row.q, p[3].ax, dx);
      nx = hn::Div(nx, q);
      ny = hn::Div(ny, q);
      nz = hn::Div(nz, q);
    }
    // Scalar meaning: n = Normalize(n), the zero vector staying zero (ambient only).
    const VF len2 = hn::Add(hn::Add(hn::Mul(nx, nx), hn::Mul(ny, ny)), hn::Mul(nz, nz));
    const auto nonzero = hn::Gt(len2, hn::Zero(df));
    const VF invLen =
        hn::IfThenElseZero(nonzero, hn::Div(hn::Set(df, 1.0f), hn::Sqrt(hn::IfThenElse(nonzero, len2, hn::Set(df, 1.0f)))));
    nx = hn::Mul(nx, invLen);
    ny = hn::Mul(ny, invLen);
    nz = hn::Mul(nz, invLen);

    const FrameMaterial& m = *material_;
    VF r = hn::Set(df, m.ambientTerm.x);
    VF g = hn::Set(df, m.ambientTerm.y);
    VF b = hn::Set(df, m.ambientTerm.z);
    for (int i = 0; i < numLights_; ++i) {
      const FrameLight& light = lights_[i];
      const VF ndl = hn::Max(hn::Zero(df), Dot(nx, ny, nz, light.L));
      const VF ndh = hn::Max(hn::Zero(df), Dot(nx, ny, nz, light.H));
      const VF spec = kSpecular == SpecularKind::kExact ? PowUnit(ndh, m.shininess)
                                                         : EvalSpecularV<kSpecular>(m.spec, ndh);
      r = hn::Add(r, hn::Mul(hn::Set(df, light.color.x), Lobe(m.kd.x, ndl, m.ks.x, spec)));
      g = hn::Add(g, hn::Mul(hn::Set(df, light.color.y), Lobe(m.kd.y, ndl, m.ks.y, spec)));
      b = hn::Add(b, hn::Mul(hn::Set(df, light.color.z), Lobe(m.kd.z, ndl, m.ks.z, spec)));
    }
    return PackColor(r, g, b);
  }

 private:
  // Scalar meaning: Dot(n, v) = (nx*vx + ny*vy) + nz*vz.
  static VF Dot(VF nx, VF ny, VF nz, Vec3 v) {
    const DF df;
    return hn::Add(hn::Add(hn::Mul(nx, hn::Set(df, v.x)), hn::Mul(ny, hn::Set(df, v.y))),
                   hn::Mul(nz, hn::Set(df, v.z)));
  }
  // Scalar meaning: kd * ndl + ks * spec.
  static VF Lobe(float kd, VF ndl, float ks, VF spec) {
    const DF df;
    return hn::Add(hn::Mul(hn::Set(df, kd), ndl), hn::Mul(hn::Set(df, ks), spec));
  }

  const FrameMaterial* materials_;
  const FrameLight* lights_;
  int numLights_;
  const raster::TriangleSetup* tri_ = nullptr;
  const FrameMaterial* material_ = nullptr;
};

}  // namespace fastshade::shade::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // FASTSHADE_SHADE_PHONG_INL_H_
