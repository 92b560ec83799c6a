// The Phong methods of METHODS.md §6–§8 (`--shading phong --method NAME`), and the scalar
// control they share with their scalar references: how a span is cut into blocks, what a
// block's ends hold, and the error bounds that decide whether a block may take the cheap
// form. docs/PHONG.md derives every bound used here.
//
// The methods differ only inside a block; the cutting is common. A span (at most one
// tile wide) is cut at pixel columns that are multiples of 2^m, m chosen per block by
// bisection (§6, §7): a block [xs, xs + S) aligned to S in 64, 32, 16 has its ends at the
// first pixel of the span in it and at the first pixel of the next block (the span's last
// pixel for the last block), exact unit normals there, and either passes its method's
// error bound (interpolate from the ends) or is bisected. A block of kPhongBlockMin
// pixels that still fails is shaded exactly. Block sizes are multiples of the widest float
// vector, so no vector straddles two blocks and every SIMD target and the scalar reference
// cut a span the same way.
#pragma once

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <vector>

#include "fastshade/math.h"
#include "shade/lighting.h"
#include "shade/methods.h"

namespace fastshade::shade {

inline constexpr int kPhongBlockMax = 64;  // the tile width: a span lies in one such block
inline constexpr int kPhongBlockMin = 16;  // the widest float vector (AVX-512)
// Spans shorter than this are shaded exactly: two end evaluations cost more than they save.
inline constexpr int kPhongMinSpan = 16;
// The blocked methods keep per-light state on the stack for at most kPhongMaxLights
// (shade/methods.h); a frame with more lights runs `exact` (the registry's fallback).

// What an error of a dot product costs one light's contribution, max over the colour
// channels: kd = max_c color_c·kd_c, ks = max_c color_c·ks_c.
struct PhongLightWeight {
  float kd = 0, ks = 0;
};

// Per material, the constants of the bounds (PhongBounds, built once per frame).
struct PhongMaterialBounds {
  float n = 0;          // shininess
  float slope = 0;      // max over γ in [0, π/2] of |d/dγ cos^n γ|
  float curvature = 0;  // max over u in [0, 1] of n(n−1)u^(n−2)(1−u²) + n·u^n (n >= 2)
  // Upper bounds of u^k on [0, 1] by table: pow[j][i] = (i/64)^(n − j), read at ceil(64u);
  // infinite where n − j < 0 (u^k then falls with u, and the block's least u is unknown).
  std::array<std::array<float, 65>, 3> pow{};
  std::vector<PhongLightWeight> lights;
  // Re-seed interval of the slerp recurrence, in steps (docs/PHONG.md, "Drift").
  int slerpReseedSteps = 1;
  // Upper bound of u^(n − j) for u <= 1: the table entry at or above u.
  float PowBound(int j, float u) const {
    if (!(u > 0.0f)) return 0.0f;
    const int i = std::min(64, int(std::ceil(u * 64.0f)));
    return pow[j][i];
  }
};

// tolerance: the frame's method tolerance (sets the slerp re-seed interval).
PhongMaterialBounds MakePhongMaterialBounds(const FrameMaterial& m, const FrameLight* lights, int numLights,
                                            float tolerance);

// The shading of one block end: the interpolated normal at pixel x, normalized.
struct PhongEnd {
  int x = 0;
  Vec3 n;          // unit normal (zero when the interpolated normal is zero)
  float len = 0;   // length of the interpolated normal
  float ndl[kPhongMaxLights], ndh[kPhongMaxLights];  // N·L, N·H of the unit normal, unclamped
  Vec3 intensity;  // hybrid: the Blinn-Phong sum, not yet clamped
};

// What ForEachPhongBlock needs of the frame for one triangle.
struct PhongSpanContext {
  Method method = Method::kPhongExact;
  float tolerance = 1.0f / 255.0f;  // max intensity error a block may add
  const FrameMaterial* material = nullptr;
  const PhongMaterialBounds* bounds = nullptr;
  const FrameLight* lights = nullptr;
  int numLights = 0;
  bool specular = true;  // false: the triangle takes the diffuse-only model
  // AcceptPhongPatch passed for the triangle in this tile: every block of it passes.
  bool patchPasses = false;
};

// Normal `interpolated` (linear, not unit) at pixel x: normalized, with its dot products and
// (hybrid) its unclamped intensity.
PhongEnd EvalPhongEnd(const PhongSpanContext& c, int x, Vec3 interpolated);

// Whether the block between ends a and b may take the method's cheap form: its error bound
// (docs/PHONG.md) is within 0.9·tolerance, the rest left for rounding.
bool AcceptPhongBlock(const PhongSpanContext& c, const PhongEnd& a, const PhongEnd& b);

// Whether a rectangle of pixels passes as a whole: corners are EvalPhongEnd at its four
// corners, (x0, y0), (x1, y0), (x0, y1), (x1, y1), and the linear normal anywhere in it is a
// convex combination of theirs. Then adaptive-normalize uses the linear normal unnormalized
// (its length >= the least over the patch), hybrid interpolates the corners' intensity
// bilinearly (twice the 1-D bound: the bilinear error is at most the sum of a row's and a
// column's linear one), and slerp needs no block test (one block per span).
bool AcceptPhongPatch(const PhongSpanContext& c, const PhongEnd corners[4]);

// Side of the square cells of a tile in which a triangle's bounding box is cut into the
// rectangles AcceptPhongPatch decides (shade/phong_cells.h, PhongTileCells): a multiple of
// the widest vector, so a vector never straddles two cells.
inline constexpr int kPhongCell = 16;

// Calls leaf(px0, px1, a, b) for the pixels [px0, px1) of span [x0, x1), in order: a and b
// are the block's ends when it passed its bound (a->x <= px0 < px1 <= b->x + 1), both null
// when the pixels are to be shaded exactly. normalAt(x) is the interpolated normal at x,
// exactly as the per-pixel shader evaluates it.
template <class NormalAt, class Leaf>
void ForEachPhongBlock(const PhongSpanContext& c, int x0, int x1, NormalAt&& normalAt, Leaf&& leaf) {
  if (c.method == Method::kPhongExact || c.method == Method::kFastRsqrt || x1 - x0 < kPhongMinSpan) {
    leaf(x0, x1, nullptr, nullptr);
    return;
  }
  auto end = [&](int x) { return EvalPhongEnd(c, x, normalAt(x)); };
  if (c.patchPasses) {
    const PhongEnd a = end(x0), b = end(x1 - 1);
    leaf(x0, x1, &a, &b);
    return;
  }
  // Block [xs, xs + size) of the span, ends a and b (a.x = max(xs, x0), b.x = min(xs + size,
  // x1 − 1)). Depth at most log2(kPhongBlockMax / kPhongBlockMin) = 2.
  auto visit = [&](auto&& self, int xs, int size, const PhongEnd& a, const PhongEnd& b) -> void {
    const int px1 = std::min(xs + size, x1);
    if (AcceptPhongBlock(c, a, b)) return leaf(a.x, px1, &a, &b);
    while (size > kPhongBlockMin) {
      const int mid = xs + size / 2;
      size /= 2;
      if (mid <= a.x) {
        xs = mid;  // the left half holds none of the span: same ends, same verdict
      } else if (mid >= x1) {
        // the right half holds none of the span: same ends
      } else {
        const PhongEnd m = end(mid);
        self(self, xs, size, a, m);
        self(self, mid, size, m, b);
        return;
      }
    }
    leaf(a.x, px1, nullptr, nullptr);
  };
  PhongEnd a = end(x0);
  for (int xs = x0 & ~(kPhongBlockMax - 1); xs < x1; xs += kPhongBlockMax) {
    const PhongEnd b = end(std::min(xs + kPhongBlockMax, x1 - 1));
    visit(visit, xs, kPhongBlockMax, a, b);
    a = b;
  }
}

// What the blocked methods did in the frames since the last Reset (bench notes, tests): the
// span pixels of blocks that passed their bound, those shaded exactly, and the block ends
// evaluated. Tile workers add their totals once per tile.
struct PhongCounters {
  std::atomic<uint64_t> cheapPixels{0};
  std::atomic<uint64_t> exactPixels{0};
  std::atomic<uint64_t> ends{0};
  void Reset() {
    cheapPixels = 0;
    exactPixels = 0;
    ends = 0;
  }
  void Add(uint64_t cheap, uint64_t exact, uint64_t numEnds) {
    cheapPixels.fetch_add(cheap, std::memory_order_relaxed);
    exactPixels.fetch_add(exact, std::memory_order_relaxed);
    ends.fetch_add(numEnds, std::memory_order_relaxed);
  }
};
PhongCounters& GetPhongCounters();

// Slerp between unit normals a and b over steps pixels (§8): N(t) = a·cos(tφ) + T·sin(tφ)
// with φ = ψ/steps, ψ the angle between them and T the unit tangent at a toward b. Any dot
// product with N is P·cos(tφ) + Q·sin(tφ), P = a·v, Q = T·v.
struct SlerpBasis {
  float phi = 0;  // angle per pixel (0 for equal or opposite ends: constant a)
  Vec3 a, tangent;
};

inline SlerpBasis MakeSlerpBasis(Vec3 a, Vec3 b, int steps) {
  SlerpBasis s;
  s.a = a;
  const Vec3 axb = Cross(a, b);
  const float sinPsi = std::sqrt(Dot(axb, axb));
  const float cosPsi = Dot(a, b);
  // atan2 of the cross and dot products: accurate for small angles, where acos is not.
  const float psi = std::atan2(sinPsi, cosPsi);
  if (steps <= 0 || !(sinPsi > 1e-7f)) return s;
  s.phi = psi / float(steps);
  s.tangent = (b - a * cosPsi) * (1.0f / sinPsi);
  return s;
}

// Closed-form slerp of dot product v at pixel offset t (the reference of the recurrence).
inline float SlerpDot(const SlerpBasis& s, Vec3 v, int t) {
  const double angle = double(t) * double(s.phi);
  return float(double(Dot(s.a, v)) * std::cos(angle) + double(Dot(s.tangent, v)) * std::sin(angle));
}

// Test hook: N·L and N·H of `light` by the SIMD recurrence of the slerp method between ends
// a and b, re-seeded every `reseed` steps, for pixels from a.x rounded down to a whole
// vector of the active target up to b.x: ndl[i] and ndh[i] hold pixel (a.x & ~(W − 1)) + i.
// The arrays need b.x − a.x + 1 + 2·16 entries.
void SlerpRecurrenceDots(const PhongEnd& a, const PhongEnd& b, const FrameLight& light, int reseed, float* ndl,
                         float* ndh);

// The Blinn-Phong sum for the given dot products (unclamped, as hybrid interpolates it).
inline Vec3 BlinnPhongFromDots(const FrameMaterial& m, const FrameLight* lights, int count, const float* ndl,
                               const float* ndh, bool specular) {
  Vec3 c = m.ambientTerm;
  for (int i = 0; i < count; ++i) {
    const float d = std::max(0.0f, ndl[i]);
    const float s = specular ? SpecularTerm(m, std::max(0.0f, ndh[i])) : 0.0f;
    c.x = c.x + lights[i].color.x * (m.kd.x * d + m.ks.x * s);
    c.y = c.y + lights[i].color.y * (m.kd.y * d + m.ks.y * s);
    c.z = c.z + lights[i].color.z * (m.kd.z * d + m.ks.z * s);
  }
  return c;
}

}  // namespace fastshade::shade
