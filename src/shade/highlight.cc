#include "shade/highlight.h"

#include <algorithm>

namespace fastshade::shade {

EdgePeak MaxAlongEdge(Dir3 U, Dir3 V, Dir3 H) {
  const double lu = NormD(U), lv = NormD(V);
  const double a = lu > 0.0 ? DotD(U, H) / lu : 0.0, b = lv > 0.0 ? DotD(V, H) / lv : 0.0;
  EdgePeak r;
  r.value = std::max(a, b);
  r.u = b > a ? 1.0 : 0.0;
  // A zero endpoint: N(u) points along the other endpoint for every u in (0, 1].
  if (!(lu > 0.0 && lv > 0.0)) return r;
  const Dir3 u = ScaleD(U, 1.0 / lu), v = ScaleD(V, 1.0 / lv);
  const double tau = EdgePeakParameter(a, b, DotD(u, v));
  if (!(tau > 0.0 && tau < 1.0)) return r;
  const Dir3 n = Lerp(u, v, tau);
  const double ln = NormD(n);
  if (!(ln > 1e-12)) return r;  // opposite endpoints: no arc between them
  const double value = DotD(n, H) / ln;
  if (value > r.value) {
    r.value = value;
    // τ is the parameter between the unit vectors; with |U| != |V| the same direction lies
    // at u = τ|U| / ((1 − τ)|V| + τ|U|) of the segment between U and V.
    r.u = tau * lu / ((1.0 - tau) * lv + tau * lu);
    r.interior = true;
  }
  return r;
}

bool InteriorPeak(const Dir3 U[3], Dir3 H, double beta[3]) {
  const Dir3 c0 = CrossD(U[1], U[2]), c1 = CrossD(U[2], U[0]), c2 = CrossD(U[0], U[1]);
  const double d = DotD(U[0], c0);
  if (!(std::abs(d) > 1e-9 * NormD(U[0]) * NormD(U[1]) * NormD(U[2]))) return false;
  // H = Σ w_i U_i with w_i = H·(U_j × U_k) / d (Cramer); inside the cone iff every w_i >= 0.
  const double w0 = DotD(H, c0) / d, w1 = DotD(H, c1) / d, w2 = DotD(H, c2) / d;
  if (!(w0 >= 0.0 && w1 >= 0.0 && w2 >= 0.0)) return false;
  const double sum = w0 + w1 + w2;
  if (!(sum > 0.0)) return false;
  beta[0] = w0 / sum, beta[1] = w1 / sum, beta[2] = w2 / sum;
  return true;
}

namespace {

// The unit vertex normals of a triangle and their pairwise cosines, shared by all lights.
struct UnitTriangle {
  Dir3 u[3];
  double c[3];  // c[k] = û_i·û_j for the edge opposite vertex k
  bool reliable = false;  // no zero normal, no two normals more than 90° apart
};

UnitTriangle MakeUnitTriangle(const Dir3 U[3]) {
  UnitTriangle t;
  for (int i = 0; i < 3; ++i) {
    const double l = NormD(U[i]);
    if (!(l > 0.0)) return t;
    t.u[i] = ScaleD(U[i], 1.0 / l);
  }
  for (int k = 0; k < 3; ++k) t.c[k] = DotD(t.u[(k + 1) % 3], t.u[(k + 2) % 3]);
  t.reliable = t.c[0] >= 0.0 && t.c[1] >= 0.0 && t.c[2] >= 0.0;
  return t;
}

bool PossibleOnUnitTriangle(const UnitTriangle& t, Dir3 H, double cutoff) {
  if (cutoff > 1.0 + kHighlightBoundMargin) return false;  // max(0, N̂·H) <= 1 < cutoff
  const double reach = cutoff - kHighlightBoundMargin;  // visible where max(0, N̂·H) >= reach
  if (reach <= 0.0 || !t.reliable) return true;
  const double a[3] = {DotD(t.u[0], H), DotD(t.u[1], H), DotD(t.u[2], H)};
  if (std::max({a[0], a[1], a[2]}) >= reach) return true;
  for (int k = 0; k < 3; ++k) {
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    const double tau = EdgePeakParameter(a[i], a[j], t.c[k]);
    if (!(tau > 0.0 && tau < 1.0)) continue;
    const Dir3 n = Lerp(t.u[i], t.u[j], tau);
    if (DotD(n, H) >= reach * NormD(n)) return true;
  }
  double beta[3];
  return InteriorPeak(t.u, H, beta);  // the maximum is 1 >= reach
}

}  // namespace

bool HighlightPossible(const Dir3 U[3], Dir3 H, double cutoff) {
  return PossibleOnUnitTriangle(MakeUnitTriangle(U), H, cutoff);
}

bool TriangleMayHaveHighlight(const Vec3 n[3], float sign, const FrameLight* lights, int numLights,
                              const float* cutoff) {
  // First the cheap answer of most triangles where highlights are wide (small exponents):
  // a vertex reaches a cutoff. In float, on the unit vertex normals (off by ~1e-7, far
  // below the margin); a "no" here is decided again in double below.
  for (int l = 0; l < numLights; ++l) {
    if (cutoff[l] > 1.0f + float(kHighlightBoundMargin)) continue;
    const float reach = cutoff[l] - float(kHighlightBoundMargin);
    for (int i = 0; i < 3; ++i)
      if (sign * Dot(n[i], lights[l].H) >= reach) return true;
  }
  const Dir3 U[3] = {ScaleD(ToDir(n[0]), sign), ScaleD(ToDir(n[1]), sign), ScaleD(ToDir(n[2]), sign)};
  const UnitTriangle t = MakeUnitTriangle(U);
  for (int l = 0; l < numLights; ++l)
    if (PossibleOnUnitTriangle(t, ToDir(lights[l].H), cutoff[l])) return true;
  return false;
}

std::vector<float> AdaptiveCutoffs(const std::vector<FrameMaterial>& materials, const std::vector<FrameLight>& lights) {
  const size_t nl = lights.size();
  std::vector<float> out(materials.size() * nl, -1.0f);
  const double budget = kAdaptiveBudgetLevels / double(std::max<size_t>(1, nl));
  for (size_t m = 0; m < materials.size(); ++m) {
    const FrameMaterial& mat = materials[m];
    for (size_t l = 0; l < nl; ++l) {
      const Vec3 c = lights[l].color;
      const double k = 255.0 * std::max({double(c.x) * mat.ks.x, double(c.y) * mat.ks.y, double(c.z) * mat.ks.z});
      // The skipped amount in levels at N·H = t (t a float, as the shaders have it).
      auto term = [&](float t) { return k * double(SpecularTerm(mat, t)); };
      float cut;
      if (!(k > 0.0) || term(1.0f) <= budget) {
        cut = 2.0f;  // never visible (k = 0: skipping adds exactly nothing)
      } else if (!(term(0.0f) <= budget)) {
        cut = -1.0f;  // visible even at N·H = 0 (shininess 0: t^0 = 1)
      } else {
        float lo = 0.0f, hi = 1.0f;  // term(lo) <= budget < term(hi)
        for (int it = 0; it < 60; ++it) {
          const float mid = 0.5f * (lo + hi);
          if (mid == lo || mid == hi) break;
          (term(mid) <= budget ? lo : hi) = mid;
        }
        cut = lo;  // a pixel skips where N·H < cut <= lo, so its term is <= term(lo)
      }
      out[m * nl + l] = cut;
    }
  }
  return out;
}

}  // namespace fastshade::shade
