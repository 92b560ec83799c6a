// Where a highlight lies on a triangle (METHODS.md §4) and whether one can be visible at all
// (§9, adaptive shading). docs/HIGHLIGHTS.md derives everything here.
//
// Light and viewer at infinity: H is one vector per light for the whole frame. The normal
// over a triangle is N(β) = Σ β_i U_i (β barycentric in the parameter the shading
// interpolates in, U_i the vertex normals, not necessarily unit), shaded as N̂ = N/|N|. The
// set of the N̂ is the spherical triangle spanned by the U_i, so the largest N̂·H is
//   1            when H lies inside it (H in the cone of U_0, U_1, U_2: an interior peak),
//   else         the largest of the three edge maxima, each at the §4 point
//                t* = (b − a·c) / ((1 − c)(a + b)) of the edge (a = û_i·H, b = û_j·H,
//                c = û_i·û_j, unit vectors) when 0 < t* < 1, or at a vertex.
// All in double: the edges of smooth meshes have c close to 1, where float would lose the
// difference 1 − c.
#pragma once

#include <cmath>
#include <vector>

#include "fastshade/math.h"
#include "shade/lighting.h"

namespace fastshade::shade {

struct Dir3 {
  double x = 0, y = 0, z = 0;
};
inline Dir3 ToDir(Vec3 v) { return {v.x, v.y, v.z}; }
inline double DotD(Dir3 a, Dir3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Dir3 CrossD(Dir3 a, Dir3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
inline double NormD(Dir3 a) { return std::sqrt(DotD(a, a)); }
inline Dir3 Lerp(Dir3 a, Dir3 b, double t) {
  return {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.z + t * (b.z - a.z)};
}
inline Dir3 ScaleD(Dir3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
inline Dir3 AddD(Dir3 a, Dir3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }

// §4 for unit vectors: the stationary point of N̂(t)·H on N(t) = (1 − t)û + t·v̂, or NaN
// where there is none (a + b <= 0 or c = 1). Only where it lies in (0, 1) is it the maximum
// of the arc (docs/HIGHLIGHTS.md: a maximum inside the arc implies a + b > 0).
inline double EdgePeakParameter(double a, double b, double c) {
  const double den = (1.0 - c) * (a + b);
  return den > 0.0 ? (b - a * c) / den : NAN;
}

// The largest N̂·H on the segment N(u) = (1 − u)U + uV, u in [0, 1]; a zero normal counts
// as N̂·H = 0 (the span shaders shade it with the ambient term only).
struct EdgePeak {
  double value = 0;       // max of N̂(u)·H over [0, 1]
  double u = 0;           // where: 0 or 1 at an endpoint
  bool interior = false;  // the §4 point lies strictly inside and is the maximum
};
EdgePeak MaxAlongEdge(Dir3 U, Dir3 V, Dir3 H);

// The interior peak: β >= 0 with Σβ = 1 and Σ β_i U_i a positive multiple of H (Cramer:
// β_i ∝ H·(U_j × U_k)). False when H is outside the cone of the U_i or the U_i are
// (nearly) coplanar, |U_0·(U_1 × U_2)| <= 1e-9·|U_0||U_1||U_2|: such a triangle of normals
// is thinner than its edges can hide (docs/HIGHLIGHTS.md, "Conservative").
bool InteriorPeak(const Dir3 U[3], Dir3 H, double beta[3]);

// Adaptive shading (§9). Whether max(0, N̂·H) can reach `cutoff` anywhere on the triangle
// of normals U: false only when the exact maximum (interior peak or edge maxima) plus
// kHighlightBoundMargin stays below it. Conservative also where the analysis would be
// unreliable: a zero normal, or two vertex normals more than 90° apart.
bool HighlightPossible(const Dir3 U[3], Dir3 H, double cutoff);

// Added to the exact maximum before it is compared with a cutoff. It covers the float
// rounding of the per-pixel normal (the plane evaluation and normalization, ~1e-6) and
// the thin normal triangles whose interior peak InteriorPeak does not look for (their
// interior lies within 2e-5 of their edges; N̂·H is 1-Lipschitz in the angle). Its cost:
// a triangle whose true maximum lies within 2e-4 below a cutoff keeps the full model.
inline constexpr double kHighlightBoundMargin = 2e-4;

// The budget of adaptive shading: the specular terms a pixel skips add up to less than
// this many 8-bit levels, so rounding moves the pixel by at most 1 (round(v) and
// round(v − d) differ by at most one for 0 <= d < 1). Half a level, not one, leaves room
// for the SIMD evaluators' ~1e-6 difference from the scalar ones the cutoffs are found with.
inline constexpr double kAdaptiveBudgetLevels = 0.5;

// Per material m and light l, cutoff[m * lights.size() + l]: wherever max(0, N·H) is below
// it, light l's specular term of material m is at most kAdaptiveBudgetLevels / lights.size()
// 8-bit levels in every channel (255·color_c·ks_c·spec(t) with the material's evaluator,
// which is non-decreasing in t). Greater than 1: the term never matters (ks or the light
// is black); negative: it always may (spec(0) > 0, as for shininess 0). Found by
// bisection on the scalar evaluator, 60 steps, keeping the side that passes.
std::vector<float> AdaptiveCutoffs(const std::vector<FrameMaterial>& materials, const std::vector<FrameLight>& lights);

// Whether some light's specular term can be visible on a triangle with vertex normals n
// (sign −1: a back face lit with the flipped normals). cutoff: the material's row of
// AdaptiveCutoffs.
bool TriangleMayHaveHighlight(const Vec3 n[3], float sign, const FrameLight* lights, int numLights,
                              const float* cutoff);

}  // namespace fastshade::shade
