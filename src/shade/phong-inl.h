// Phong shading, methods "exact" and "fast-rsqrt": the world normal interpolated linearly in
// screen space, normalized per pixel (an exact square root and division, or the reciprocal
// square root estimate and one Newton step), the full Blinn-Phong model per pixel. The
// specular power is the evaluator kSpecular of specular-inl.h (exact: pow evaluated as
// exp(n·log(x))), with each material's constants. The accelerated methods of
// phong_methods-inl.h share the lighting (ShadeFromDots) and shade exactly with this.
#if defined(FASTSHADE_SHADE_PHONG_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef FASTSHADE_SHADE_PHONG_INL_H_
#undef FASTSHADE_SHADE_PHONG_INL_H_
#else
#define FASTSHADE_SHADE_PHONG_INL_H_
#endif

#include "shade/lighting.h"
#include "shade/span_common-inl.h"
#include "shade/specular-inl.h"
#include "shade/tile_kernel-inl.h"

HWY_BEFORE_NAMESPACE();
namespace fastshade::shade::HWY_NAMESPACE {

// Scalar meaning: Dot(n, v) = (nx*vx + ny*vy) + nz*vz.
HWY_INLINE VF DotV(VF nx, VF ny, VF nz, Vec3 v) {
  const DF df;
  return hn::Add(hn::Add(hn::Mul(nx, hn::Set(df, v.x)), hn::Mul(ny, hn::Set(df, v.y))), hn::Mul(nz, hn::Set(df, v.z)));
}

// Scalar meaning: n = Normalize(n), the zero vector staying zero (ambient only); an exact
// square root and division (kFastRsqrt: the hardware reciprocal square root estimate and one
// Newton step r·(1.5 − 0.5·len²·r²), relative error <= 2e-7 on x86 targets, <= 5e-6 on
// SCALAR, whose estimate is the 0x5F3759DF guess with one step already).
template <bool kFastRsqrt>
HWY_INLINE void NormalizeV(VF& nx, VF& ny, VF& nz) {
  const DF df;
  const VF len2 = hn::Add(hn::Add(hn::Mul(nx, nx), hn::Mul(ny, ny)), hn::Mul(nz, nz));
  const auto nonzero = hn::Gt(len2, hn::Zero(df));
  const VF safe = hn::IfThenElse(nonzero, len2, hn::Set(df, 1.0f));
  VF invLen;
  if constexpr (kFastRsqrt) {
    const VF r = hn::ApproximateReciprocalSqrt(safe);
    const VF halfLen2 = hn::Mul(hn::Set(df, 0.5f), safe);
    invLen = hn::Mul(r, hn::Sub(hn::Set(df, 1.5f), hn::Mul(halfLen2, hn::Mul(r, r))));
  } else {
    invLen = hn::Div(hn::Set(df, 1.0f), hn::Sqrt(safe));
  }
  invLen = hn::IfThenElseZero(nonzero, invLen);
  nx = hn::Mul(nx, invLen);
  ny = hn::Mul(ny, invLen);
  nz = hn::Mul(nz, invLen);
}

// The Blinn-Phong model on whole vectors from each light's N·L and N·H, which
// dots(i, &ndl, &ndh) gives for light i (unclamped); specular false: the diffuse-only model.
// Scalar meaning: PackColor(ShadeBlinnPhong(...)) of lighting.h.
template <SpecularKind kSpecular, class DotsFn>
HWY_INLINE VU ShadeFromDots(const FrameMaterial& m, const FrameLight* lights, int numLights, bool specular,
                            DotsFn&& dots) {
  const DF df;
  VF r = hn::Set(df, m.ambientTerm.x);
  VF g = hn::Set(df, m.ambientTerm.y);
  VF b = hn::Set(df, m.ambientTerm.z);
  for (int i = 0; i < numLights; ++i) {
    const FrameLight& light = lights[i];
    VF ndl, ndh;
    dots(i, &ndl, &ndh);
    ndl = hn::Max(hn::Zero(df), ndl);
    VF spec = hn::Zero(df);
    if (specular) {
      ndh = hn::Max(hn::Zero(df), ndh);
      spec = kSpecular == SpecularKind::kExact ? PowUnit(ndh, m.shininess) : EvalSpecularV<kSpecular>(m.spec, ndh);
    }
    // Scalar meaning: c += color * (kd * ndl + ks * spec).
    r = hn::Add(r, hn::Mul(hn::Set(df, light.color.x),
                           hn::Add(hn::Mul(hn::Set(df, m.kd.x), ndl), hn::Mul(hn::Set(df, m.ks.x), spec))));
    g = hn::Add(g, hn::Mul(hn::Set(df, light.color.y),
                           hn::Add(hn::Mul(hn::Set(df, m.kd.y), ndl), hn::Mul(hn::Set(df, m.ks.y), spec))));
    b = hn::Add(b, hn::Mul(hn::Set(df, light.color.z),
                           hn::Add(hn::Mul(hn::Set(df, m.kd.z), ndl), hn::Mul(hn::Set(df, m.ks.z), spec))));
  }
  return PackColor(r, g, b);
}

// The full model for a unit (or zero) normal.
template <SpecularKind kSpecular>
HWY_INLINE VU ShadeUnitNormal(const FrameMaterial& m, const FrameLight* lights, int numLights, bool specular, VF nx,
                              VF ny, VF nz) {
  return ShadeFromDots<kSpecular>(m, lights, numLights, specular, [&](int i, VF* ndl, VF* ndh) {
    *ndl = DotV(nx, ny, nz, lights[i].L);
    *ndh = DotV(nx, ny, nz, lights[i].H);
  });
}

template <bool kPerspective, SpecularKind kSpecular = SpecularKind::kExact, bool kFastRsqrt = false>
class PhongShader {
 public:
  using Row = AttributeRow;  // the world normal's x, y, z
  PhongShader(const FrameMaterial* materials, const FrameLight* lights, int numLights, Vec3 sceneAmbient)
      : materials_(materials), lights_(lights), numLights_(numLights), sceneAmbient_(sceneAmbient) {}

  void BeginTriangle(const raster::TriangleSetup& tri) {
    tri_ = &tri;
    // Only a triangle with a colour of its own pays for a copy of its material.
    if (tri.flags & raster::kTriangleColor) {
      triangleMaterial_ = TriangleMaterial(materials_, sceneAmbient_, tri);
      material_ = &triangleMaterial_;
    } else {
      material_ = &materials_[tri.material];
    }
    specular_ = !(tri.flags & raster::kNoHighlight);  // adaptive shading: per triangle
  }
  Row BeginRow(const raster::TriangleSetup& tri, int dy) const { return BeginAttributeRow<kPerspective>(tri, dy); }
  VU Shade(const Row& row, VF dx) const {
    VF nx, ny, nz;
    EvalAttributes<kPerspective>(*tri_, row, dx, &nx, &ny, &nz);
    NormalizeV<kFastRsqrt>(nx, ny, nz);
    return ShadeUnitNormal<kSpecular>(*material_, lights_, numLights_, specular_, nx, ny, nz);
  }

 private:
  const FrameMaterial* materials_;
  const FrameLight* lights_;
  int numLights_;
  Vec3 sceneAmbient_;
  const raster::TriangleSetup* tri_ = nullptr;
  FrameMaterial triangleMaterial_;
  const FrameMaterial* material_ = nullptr;
  bool specular_ = true;
};

// exact and fast-rsqrt: the per-pixel shader, with the specular evaluator as a template
// parameter (one switch per tile, none per pixel), affine or perspective-correct.
template <Method M>
  requires(M == Method::kPhongExact || M == Method::kFastRsqrt)
struct TileKernel<M> {
  static constexpr bool kFastRsqrt = M == Method::kFastRsqrt;
  static uint64_t Shade(const FrameShading& s, const raster::TileTriangles& tris, raster::TileBuffer* fb) {
    return WithSpecularKind(s.specular, [&](auto spec) -> uint64_t {
      constexpr SpecularKind kSpec = decltype(spec)::value;
      const FrameMaterial* materials = s.materials.data();
      const FrameLight* lights = s.lights.data();
      const int numLights = int(s.lights.size());
      if (s.perspectiveCorrect)
        return ShadeTileSpans(
            tris, fb, PerPixel<PhongShader<true, kSpec, kFastRsqrt>>(materials, lights, numLights, s.sceneAmbient));
      return ShadeTileSpans(
          tris, fb, PerPixel<PhongShader<false, kSpec, kFastRsqrt>>(materials, lights, numLights, s.sceneAmbient));
    });
  }
};

}  // namespace fastshade::shade::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // FASTSHADE_SHADE_PHONG_INL_H_
