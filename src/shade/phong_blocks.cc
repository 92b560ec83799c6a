// Block ends and error bounds of the Phong methods (phong_blocks.h; derived in
// docs/PHONG.md). Everything here runs once per block end or block, never per pixel.
#include "shade/phong_blocks.h"

#include <limits>

namespace fastshade::shade {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// Rounding error of one step of the cosine recurrence x' = (2C)·x − x_prev for |x| <= 1:
// the product, the difference and the constant 2C, each half an ulp of a value <= 2.
constexpr double kRecurrenceStepError = 4.0 * 0x1p-24;

}  // namespace

PhongMaterialBounds MakePhongMaterialBounds(const FrameMaterial& m, const FrameLight* lights, int numLights,
                                            float tolerance) {
  PhongMaterialBounds b;
  const double n = m.shininess;
  b.n = m.shininess;
  // slope: max |d/dγ cos^n γ| = n·cos^(n−1)γ·sinγ; unbounded for 0 < n < 1 (at γ = π/2).
  // curvature: max over u of n(n−1)u^(n−2)(1−u²) + n·u^n, finite for n = 0 and n >= 2.
  // Both by a scan of γ in [0, π/2] (u = cos γ), 1024 steps of 1.5e-3 rad, fine against the
  // lobe's width of about 1/sqrt(n) rad up to n = 10^4, with 2% added for the maxima between
  // samples. Once per material and frame: 2048 pow calls.
  if (n == 0.0) {
    b.slope = 0, b.curvature = 0;
  } else {
    double slope = 0, curvature = 0;
    for (int i = 0; i <= 1024; ++i) {
      const double g = (i / 1024.0) * 1.5707963267948966;
      const double u = std::cos(g), un2 = std::pow(u, n - 2.0);
      slope = std::max(slope, n * un2 * u * std::sin(g));
      curvature = std::max(curvature, n * (n - 1.0) * un2 * (1.0 - u * u) + n * un2 * u * u);
    }
    b.slope = n < 1.0 ? kInf : float(slope * 1.02);
    b.curvature = n < 2.0 ? kInf : float(curvature * 1.02);
  }
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i <= 64; ++i) b.pow[j][i] = n - j < 0.0 ? kInf : float(std::pow(i / 64.0, n - j));
  double sensitivity = 0;  // intensity change per unit change of every N·L and N·H
  for (int l = 0; l < numLights; ++l) {
    const Vec3 c = lights[l].color;
    PhongLightWeight w;
    w.kd = std::max({c.x * m.kd.x, c.y * m.kd.y, c.z * m.kd.z, 0.0f});
    w.ks = std::max({c.x * m.ks.x, c.y * m.ks.y, c.z * m.ks.z, 0.0f});
    b.lights.push_back(w);
    sensitivity += w.kd + w.ks * std::max(n, 1.0);
  }
  // Drift: after k steps from exact seeds the recurrence's error is at most
  // ε·(k+1)(k+2)/2 (each step's rounding grows at most linearly: |sin(jθ)/sin θ| <= j), so
  // re-seed after the largest k that keeps sensitivity times it within a quarter of the
  // tolerance.
  int k = 1;
  while (k < (1 << 20) &&
         kRecurrenceStepError * double(k + 2) * double(k + 3) / 2.0 * sensitivity <= 0.25 * tolerance)
    ++k;
  b.slerpReseedSteps = k;
  return b;
}

PhongEnd EvalPhongEnd(const PhongSpanContext& c, int x, Vec3 interpolated) {
  PhongEnd e;
  e.x = x;
  const float len2 = Dot(interpolated, interpolated);
  e.len = len2 > 0.0f && std::isfinite(len2) ? std::sqrt(len2) : 0.0f;
  e.n = e.len > 0.0f ? interpolated * (1.0f / e.len) : Vec3{0, 0, 0};
  for (int i = 0; i < c.numLights; ++i) {
    e.ndl[i] = Dot(e.n, c.lights[i].L);
    e.ndh[i] = Dot(e.n, c.lights[i].H);
  }
  if (c.method == Method::kHybrid)
    e.intensity = BlinnPhongFromDots(*c.material, c.lights, c.numLights, e.ndl, e.ndh, c.specular);
  return e;
}

PhongCounters& GetPhongCounters() {
  static PhongCounters counters;
  return counters;
}

namespace {

// What the bounds need of a set of unit normals whose spherical hull holds every normal of a
// block (its two ends) or of a triangle's part of a tile (the four corners of its bounding
// box there): the largest angle between two of them, the least and largest length of the
// linear normal, and per light the largest and least N·L and the largest N·H.
struct PhongPatch {
  float cosPsi = 1, chord2 = 0;  // of the widest pair; chord2 = |Na − Nb|²
  float lenMin = 1, lenMax = 1;
  float ndlMax[kPhongMaxLights], ndlMin[kPhongMaxLights], ndhMax[kPhongMaxLights];
};

// The method's error bound over a patch (docs/PHONG.md). rawNormal: the linear normal is
// used as it is, unnormalized (adaptive-normalize on a whole triangle), so its direction is
// exact and only its length (>= lenMin) errs.
float PhongPatchError(const PhongSpanContext& c, const PhongPatch& p, bool rawNormal, bool bilinear = false) {
  // Below π/2 every bound holds and a dot product cannot change sign twice along an arc.
  if (!(p.cosPsi > 0.0f) || !(p.lenMin > 0.0f)) return kInf;
  // ψ = 2·asin(k/2) <= 1.111·k for ψ <= π/2 (k the chord), so ψ² <= 1.2345·k².
  const float psi2 = 1.2345f * p.chord2;
  const float psi = std::sqrt(psi2);
  // Direction error of interpolating unit ends instead of the linear normal, whose lengths
  // lie in [lenMin, lenMax]: at most 1.3·ψ·(lenMax − lenMin) / (4·lenMin) (docs/PHONG.md),
  // plus, against a uniform-angle path, the non-uniform rate of a linear normal: 0.0185·ψ³.
  const float asym = 1.3f * psi * (p.lenMax - p.lenMin) / (4.0f * p.lenMin);
  const float dir = asym + 0.0185f * psi2 * psi;
  const PhongMaterialBounds& mb = *c.bounds;
  const float n = mb.n;
  float err = 0;
  for (int l = 0; l < c.numLights; ++l) {
    const PhongLightWeight w = mb.lights[l];
    // u: an upper bound of N·H in the patch. Its maximum is H itself (then every normal of
    // the patch is within ψ of H and ndhMax / cos ψ >= 1) or lies on an arc between two
    // of the normals, both within ψ of it, so max <= ndhMax / cos ψ; ndhMax <= 0 means <= 0
    // throughout (ψ < π/2). The same holds for N·L on either side of zero.
    const float u =
        c.specular && w.ks > 0.0f && p.ndhMax[l] > 0.0f ? std::min(1.0f, p.ndhMax[l] / p.cosPsi) : 0.0f;
    // |d/dθ u^n| <= n·u^(n−1) (and <= slope): the specular term's rate per radian.
    const float specRate = u > 0.0f ? std::min(mb.slope, n * mb.PowBound(1, u)) : 0.0f;
    const bool diffuseOn = p.ndlMax[l] > 0.0f;
    const bool kink = p.ndlMin[l] < 0.0f && diffuseOn;
    if (rawNormal) {
      // The length is within d of 1 (at most 1 inside a triangle of unit vertex normals, but
      // a corner outside it may be longer): N·L is off by at most d, N·H^n by at most
      // |(1 ± d)^n − 1|·u^n <= n·d·e^(n·d)·u^n.
      const float d = std::max(1.0f - p.lenMin, p.lenMax - 1.0f);
      if (diffuseOn) err += w.kd * d;
      if (u > 0.0f) err += w.ks * n * d * std::exp(std::min(n * d, 80.0f)) * mb.PowBound(0, u);
      continue;
    }
    switch (c.method) {
      case Method::kAdaptiveNormalize: {
        // The lerp of unit ends at angle <= ψ has length >= cos(ψ/2) = 1 − d (§7), which
        // scales N·L by at most d and N·H^n by at most n·d·u^n; plus the direction error.
        const float d = 0.25f * p.chord2 / (1.0f + std::sqrt(0.5f * (1.0f + p.cosPsi)));  // 1 − cos(ψ/2)
        if (diffuseOn) err += w.kd * (d + asym);
        if (u > 0.0f) err += w.ks * (n * d * mb.PowBound(0, u) + specRate * asym);
        break;
      }
      case Method::kSlerp: {
        // Slerp moves at a uniform angle per pixel: `dir` is all its error.
        if (diffuseOn) err += w.kd * dir;
        if (u > 0.0f) err += w.ks * specRate * dir;
        break;
      }
      case Method::kHybrid: {
        // The exact intensity is f(θ(x)); against f along the uniform-angle path it differs by
        // rate·dir, and linear interpolation of f along that path errs by at most
        // (ψ²/8)·max|f''| (f'' per radian²). N·L: |f''| <= 1, and a sign change inside adds
        // a kink of at most min(max N·L, −min N·L) / cos ψ. N·H^n: |f''| <= n(n−1)u^(n−2) +
        // n·u^n <= n²·u^(n−2), and <= curvature.
        const float arc = psi2 / 8.0f;
        float e = 0;
        if (diffuseOn) {
          e += w.kd * (arc + dir);
          if (kink) e += w.kd * std::min(p.ndlMax[l], -p.ndlMin[l]) / p.cosPsi;
        }
        if (u > 0.0f && n != 0.0f) e += w.ks * (arc * std::min(mb.curvature, n * n * mb.PowBound(2, u)) + specRate * dir);
        err += bilinear ? 2.0f * e : e;
        break;
      }
      default: return kInf;  // exact, fast-rsqrt: no cheap form to bound
    }
  }
  return err;
}

// The patch of `count` normals (unit n[i], linear length len[i]).
PhongPatch MakePatch(const PhongSpanContext& c, const Vec3* n, const float* len, int count) {
  PhongPatch p;
  p.lenMin = p.lenMax = len[0];
  for (int i = 0; i < count; ++i) {
    p.lenMin = std::min(p.lenMin, len[i]);
    p.lenMax = std::max(p.lenMax, len[i]);
    for (int j = i + 1; j < count; ++j) {
      const float cosIJ = Dot(n[i], n[j]);
      if (cosIJ < p.cosPsi) {
        p.cosPsi = cosIJ;
        const Vec3 chord = n[i] - n[j];
        p.chord2 = Dot(chord, chord);
      }
    }
  }
  for (int l = 0; l < c.numLights; ++l) {
    p.ndlMax[l] = p.ndhMax[l] = -kInf;
    p.ndlMin[l] = kInf;
    for (int i = 0; i < count; ++i) {
      const float ndl = Dot(n[i], c.lights[l].L), ndh = Dot(n[i], c.lights[l].H);
      p.ndlMax[l] = std::max(p.ndlMax[l], ndl);
      p.ndlMin[l] = std::min(p.ndlMin[l], ndl);
      p.ndhMax[l] = std::max(p.ndhMax[l], ndh);
    }
  }
  return p;
}

}  // namespace

bool AcceptPhongBlock(const PhongSpanContext& c, const PhongEnd& a, const PhongEnd& b) {
  if (a.x == b.x) return true;  // one pixel: it is an end, shaded exactly
  if (!(a.len > 0.0f && b.len > 0.0f)) return false;
  const Vec3 n[2] = {a.n, b.n};
  const float len[2] = {a.len, b.len};
  return PhongPatchError(c, MakePatch(c, n, len, 2), false) <= 0.9f * c.tolerance;
}

bool AcceptPhongPatch(const PhongSpanContext& c, const PhongEnd corners[4]) {
  Vec3 n[4];
  float len[4];
  Vec3 sum{0, 0, 0};
  for (int i = 0; i < 4; ++i) {
    if (!(corners[i].len > 0.0f)) return false;
    n[i] = corners[i].n;
    len[i] = corners[i].len;
    sum = sum + n[i] * len[i];
  }
  PhongPatch p = MakePatch(c, n, len, 4);
  // The linear normal over the patch is a convex combination of the corners': its length is
  // at least its projection on the direction of their sum (the corners' least length is not
  // a bound inside).
  const float sumLen = std::sqrt(Dot(sum, sum));
  if (!(sumLen > 0.0f)) return false;
  for (int i = 0; i < 4; ++i) p.lenMin = std::min(p.lenMin, Dot(n[i], sum) * len[i] / sumLen);
  return PhongPatchError(c, p, c.method == Method::kAdaptiveNormalize, c.method == Method::kHybrid) <=
         0.9f * c.tolerance;
}

}  // namespace fastshade::shade
