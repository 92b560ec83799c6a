// The lighting model of docs/scene-format.md in scalar form: used per vertex (Gouraud),
// per triangle (flat) and per pixel by the scalar reference of Phong shading.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "fastshade/math.h"
#include "fastshade/scene.h"
#include "shade/methods.h"
#include "shade/specular.h"

namespace fastshade::shade {

// A directional light with everything a pixel needs precomputed: L and H are unit
// vectors (viewer at infinity, so H is the same for every pixel).
struct FrameLight {
  Vec3 L, H, color;
};

// A material with the ambient product folded in: ambientTerm = ka * scene ambient.
struct FrameMaterial {
  Vec3 ambientTerm, kd, ks;
  float shininess;
  // The evaluator of max(0, N.H)^shininess (specular.h), resolved per frame; exact pow
  // unless the scene chooses another.
  SpecularEval spec{};
};

// A material with a colour (a vertex's, or a triangle's mean: Mesh::colors) as its diffuse
// and ambient coefficients: kd = color, ambientTerm = color * the scene's ambient light.
inline FrameMaterial WithColor(const FrameMaterial& m, Vec3 color, Vec3 sceneAmbient) {
  FrameMaterial c = m;
  c.kd = color;
  c.ambientTerm = {color.x * sceneAmbient.x, color.y * sceneAmbient.y, color.z * sceneAmbient.z};
  return c;
}

// max(0, N.H)^n by the material's evaluator; exact is std::pow(t, shininess).
inline float SpecularTerm(const FrameMaterial& m, float t) {
  return m.spec.kind == SpecularKind::kExact ? std::pow(t, m.shininess) : EvalSpecular(m.spec, t);
}

// Clamp to [0, 1] with NaN going to 0, as the SIMD kernels' Max(v, 0) does on x86
// (maxps returns its second operand when one is NaN): an overflowing material (inf - inf)
// then gives black on every target instead of an undefined float-to-int conversion.
inline float ClampUnit(float v) { return v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f; }

// Resolves a frame's specular setting (ShadingOptions::specular and specular_tolerance),
// with `byDefault` where the scene names no evaluator (the method's, shade/methods.h):
// sets every material's spec and returns the kind all of them use (ResolveFrameSpecular).
// Throws Error for a bad name or tolerance.
SpecularKind ResolveSpecular(const std::string& name, float tolerance, DefaultSpecular byDefault,
                             std::vector<FrameMaterial>* materials);

// Blinn-Phong for a unit (or zero) normal; each channel clamped to [0, 1]:
//   I = ka*ambient + sum color * (kd * max(0, N.L) + ks * max(0, N.H)^n)
// with the power by the material's specular evaluator (SpecularTerm).
// Adaptive shading (METHODS.md §9, shade/highlight.h): with `cutoff` (one per light, a
// row of AdaptiveCutoffs) light i's specular term is left out where N.H < cutoff[i], where
// it is below half a level in all; specular = false leaves every specular term out (the
// diffuse-only model of a triangle flagged raster::kNoHighlight). A term left out adds
// ks * 0 = 0, so the sum is the one the SIMD kernels' diffuse-only model computes.
inline Vec3 ShadeBlinnPhong(Vec3 n, const FrameMaterial& m, const FrameLight* lights, int count,
                            const float* cutoff = nullptr, bool specular = true) {
  Vec3 c = m.ambientTerm;
  for (int i = 0; i < count; ++i) {
    const float ndl = std::max(0.0f, Dot(n, lights[i].L));
    const float ndh = std::max(0.0f, Dot(n, lights[i].H));
    const float spec = specular && !(cutoff && ndh < cutoff[i]) ? SpecularTerm(m, ndh) : 0.0f;
    c.x = c.x + lights[i].color.x * (m.kd.x * ndl + m.ks.x * spec);
    c.y = c.y + lights[i].color.y * (m.kd.y * ndl + m.ks.y * spec);
    c.z = c.z + lights[i].color.z * (m.kd.z * ndl + m.ks.z * spec);
  }
  return {ClampUnit(c.x), ClampUnit(c.y), ClampUnit(c.z)};
}

// Whether ShadeBlinnPhong with `cutoff` keeps some light's specular term for normal n.
inline bool SpecularKept(Vec3 n, const FrameLight* lights, int count, const float* cutoff) {
  for (int i = 0; i < count; ++i)
    if (!(std::max(0.0f, Dot(n, lights[i].H)) < cutoff[i])) return true;
  return false;
}

// 8-bit value of an intensity: round(255 * clamp(I)), ties to even as the SIMD
// conversion does.
inline uint32_t ToByte(float intensity) {
  return uint32_t(std::nearbyint(ClampUnit(intensity) * 255.0f));
}

// Framebuffer pixel: R | G << 8 | B << 16 | 0xFF << 24.
inline uint32_t PackColor(uint32_t r, uint32_t g, uint32_t b) {
  return r | (g << 8) | (b << 16) | 0xFF000000u;
}
inline uint32_t PackColor(Vec3 c) { return PackColor(ToByte(c.x), ToByte(c.y), ToByte(c.z)); }

}  // namespace fastshade::shade
