#pragma once
// A triangle's unit normal and corner angles: what smooth normals weight each face by
// (ComputeSmoothNormals, mesh.cc). FaceGeometryOf is the scalar reference;
// ComputeFaceGeometry computes the same numbers, bit for bit, on whole SIMD vectors of
// triangles (face_geometry.cc). Both use only +, -, *, /, sqrt in double, in the same
// order and without contraction (-ffp-contract=off), so every target gives the same mesh.

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "fastshade/math.h"

namespace fastshade::geometry {

struct FaceGeometry {
  Vec3 normal;                            // unit; zero for a degenerate face
  float weight[3] = {0.0f, 0.0f, 0.0f};  // corner angles in radians; zero when degenerate
};

// Cephes' atan (Moshier, double: a degree 4/5 rational on |t| <= 0.66 after reducing by
// pi/4 or pi/2), as atan2 for y > 0: instead of std::atan2, a library call per corner
// that would be a large share of a big mesh's smooth normals. Written branch-free (each
// select is a lane select in the SIMD form). Max relative error against glibc's atan2
// 2.4e-16 over 20M random (y, x) pairs with y in (0, 1e6], |x| <= 1e6 and x = +-0;
// rounded to float, every one was the same float.
namespace angle {
constexpr double kP[5] = {-8.750608600031904122785e-1, -1.615753718733365076637e1,
                          -7.500855792314704667340e1, -1.228866684490136173410e2,
                          -6.485021904942025371773e1};
constexpr double kQ[5] = {2.485846490142306297962e1, 1.650270098316988542046e2,
                          4.328810604912902668951e2, 4.853903996359136964868e2,
                          1.945506571482613964425e2};
constexpr double kMoreBits = 6.123233995736765886130e-17;  // pi/2 - double(pi/2)
constexpr double kTan3Pi8 = 2.41421356237309504880;
constexpr double kPi = 3.14159265358979323846, kPi2 = 1.57079632679489661923,
                 kPi4 = 0.78539816339744830962;
}  // namespace angle

// atan2(y, x) for y > 0 and finite (x may be +-0). The reduction's argument is one
// division of y and |x| (not r = y / |x| first, then (r - 1) / (r + 1) or -1 / r): a
// third of the divisions, and one rounding instead of up to three.
inline double CornerAngle(double y, double x) {
  using namespace angle;
  const double ax = std::fabs(x);
  const bool big = y > kTan3Pi8 * ax;  // atan(y/ax) = pi/2 + atan(-ax/y)
  const bool mid = y > 0.66 * ax;      // atan(y/ax) = pi/4 + atan((y-ax)/(y+ax))
  const double num = big ? -ax : (mid ? y - ax : y);
  const double den = big ? y : (mid ? y + ax : ax);
  const double t = num / den;  // |t| <= 0.66
  const double z = t * t;
  const double p = (((kP[0] * z + kP[1]) * z + kP[2]) * z + kP[3]) * z + kP[4];
  const double q = ((((z + kQ[0]) * z + kQ[1]) * z + kQ[2]) * z + kQ[3]) * z + kQ[4];
  const double w = t * (z * p / q) + t;
  const double base = big ? kPi2 : (mid ? kPi4 : 0.0);
  const double more = big ? kMoreBits : (mid ? 0.5 * kMoreBits : 0.0);
  const double a = base + (w + more);
  return x < 0.0 ? kPi - a : a;
}

// The scalar reference. In double: the cross product of the edges, its length, and each
// corner's angle as atan2(|e1 x e2|, dot of the corner's two edges), since |e1 x e2| is
// twice the area at every corner (robust for thin triangles, unlike acos). A zero or
// non-finite cross product marks a degenerate face: normal and weights stay zero.
inline FaceGeometry FaceGeometryOf(Vec3 a, Vec3 b, Vec3 c) {
  FaceGeometry face;
  double p[3][3];
  const Vec3 v[3] = {a, b, c};
  for (int k = 0; k < 3; ++k) p[k][0] = v[k].x, p[k][1] = v[k].y, p[k][2] = v[k].z;
  double e1[3], e2[3];
  for (int i = 0; i < 3; ++i) e1[i] = p[1][i] - p[0][i], e2[i] = p[2][i] - p[0][i];
  const double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                       e1[0] * e2[1] - e1[1] * e2[0]};
  const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (!(len > 0.0) || !std::isfinite(len)) return face;
  face.normal = Vec3(static_cast<float>(n[0] / len), static_cast<float>(n[1] / len),
                     static_cast<float>(n[2] / len));
  for (int k = 0; k < 3; ++k) {
    const double* pa = p[k];
    const double* pb = p[(k + 1) % 3];
    const double* pc = p[(k + 2) % 3];
    const double dot = (pb[0] - pa[0]) * (pc[0] - pa[0]) + (pb[1] - pa[1]) * (pc[1] - pa[1]) +
                       (pb[2] - pa[2]) * (pc[2] - pa[2]);
    face.weight[k] = static_cast<float>(CornerAngle(len, dot));
  }
  return face;
}

// FaceGeometryOf for `count` consecutive triangles: triangle i has the corners
// positions[indices[3i + k]] (indices must be in range); out[i] gets its geometry. On
// the best SIMD target this machine runs.
void ComputeFaceGeometry(const Vec3* positions, const uint32_t* indices, size_t count,
                         FaceGeometry* out);

}  // namespace fastshade::geometry
