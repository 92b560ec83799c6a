// Edge functions and attribute planes on the snapped pixel grid: the integer lines every
// triangle, split piece and Sierpinski sub-triangle is rasterized by, and the linear
// functions (METHODS.md §1) its attributes are interpolated by. One definition of each,
// shared by triangle setup (setup.cc), the Sierpinski split (sierpinski.h) and the
// highlight split (shade/highlight_split.cc), so that they agree bit for bit.
#pragma once

#include <cstdint>

namespace fastshade::raster {

// Sub-pixel precision of snapped vertex positions: 1/256 pixel.
inline constexpr int kSubpixelBits = 8;
inline constexpr int kSubpixel = 1 << kSubpixelBits;

// floor(a / b) for b != 0 (C++ division truncates toward zero).
inline int64_t FloorDiv(int64_t a, int64_t b) {
  int64_t q = a / b;
  if ((a % b) != 0 && (a < 0) != (b < 0)) --q;
  return q;
}

// The pixels whose centre (k·256 + 128 in 1/256 units) lies in [lo, hi] are
// [FirstCentreFrom(lo), CentresThrough(hi)): a triangle's bounding box of pixel centres.
inline int64_t FirstCentreFrom(int64_t lo) { return FloorDiv(lo - kSubpixel / 2 + kSubpixel - 1, kSubpixel); }
inline int64_t CentresThrough(int64_t hi) { return FloorDiv(hi - kSubpixel / 2, kSubpixel) + 1; }

// The line through snapped points a and b (1/256-pixel units), E(P) = A·Px + B·Py + C:
// A = ay − by, B = bx − ax, so E > 0 on the side where a triangle (a, b, c) of positive
// area in y-down coordinates has its third vertex. Exact integers: |coordinates| < 2^25
// (twice the guard band in 1/256 pixel) keep every product within 64 bits.
struct EdgeLine {
  int64_t A = 0, B = 0, C = 0;

  static EdgeLine Through(int64_t ax, int64_t ay, int64_t bx, int64_t by) {
    EdgeLine l;
    l.A = ay - by;
    l.B = bx - ax;
    l.C = -(l.A * ax + l.B * ay);
    return l;
  }
  // The top-left rule (y down): a left edge has A > 0, a horizontal top edge A == 0, B > 0.
  bool TopLeft() const { return A > 0 || (A == 0 && B > 0); }
};

// Which pixels whose centre lies exactly on an edge the triangle owns. kTopLeft is the
// rasterizer's rule; kBottomRight is its mirror, which a triangle turned by 180° (the
// middle Sierpinski piece) needs in order to own the same pixels as the one it replays.
enum class TieRule : uint8_t { kTopLeft, kBottomRight };

// Edge i is inside where e00[i] + stepX[i]*x + stepY[i]*y >= 0 for pixel (x, y): the edge
// function at the pixel centre, in 1/256-pixel units squared, with the tie bias folded
// into e00 (a pixel whose centre lies exactly on a shared edge goes to exactly one of the
// two triangles). All exact integers, so coverage never depends on rounding.
struct EdgeSetup {
  int64_t e00[3];
  int64_t stepX[3];
  int64_t stepY[3];
};

// Twice the signed area of triangle (x0, y0), (x1, y1), (x2, y2) of snapped points, in y-down
// coordinates: positive when setup's edge functions are positive inside in this order.
inline int64_t DoubleArea(int64_t x0, int64_t y0, int64_t x1, int64_t y1, int64_t x2, int64_t y2) {
  return (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0);
}

// The rasterizer's inside test: pixel (x, y) is covered when its centre is inside (or, by
// the tie rule, owned on) all three edges.
inline bool Covers(const EdgeSetup& e, int64_t x, int64_t y) {
  bool inside = true;
  for (int i = 0; i < 3; ++i) inside &= e.e00[i] + e.stepX[i] * x + e.stepY[i] * y >= 0;
  return inside;
}

// Stores line l as edge i of e: E at the centre of pixel (0, 0), (128, 128) in 1/256 units,
// minus 1 where the tie rule leaves a centre on the line out, and the steps per pixel.
inline void StoreEdge(const EdgeLine& l, TieRule rule, int i, EdgeSetup* e) {
  const int64_t half = kSubpixel / 2;
  const bool owned = rule == TieRule::kTopLeft ? l.TopLeft() : !l.TopLeft();
  e->e00[i] = l.A * half + l.B * half + l.C - (owned ? 0 : 1);
  e->stepX[i] = l.A * kSubpixel;
  e->stepY[i] = l.B * kSubpixel;
}

// The line of edge i as StoreEdge(l, kTopLeft, i, &e) stored it: StoreEdge's inverse.
inline EdgeLine LoadEdge(const EdgeSetup& e, int i) {
  EdgeLine l;
  l.A = e.stepX[i] / kSubpixel;
  l.B = e.stepY[i] / kSubpixel;
  l.C = e.e00[i] + (l.TopLeft() ? 0 : 1) - (l.A + l.B) * (kSubpixel / 2);
  return l;
}

// Where lines a and b meet: (nx / det, ny / det) in 1/256-pixel units, by Cramer's rule in
// 128 bits (C reaches 2^50); det == 0 for parallel lines.
struct LineIntersection {
  __int128 nx, ny, det;
};
inline LineIntersection Intersect(const EdgeLine& a, const EdgeLine& b) {
  return {__int128(a.B) * b.C - __int128(b.B) * a.C, __int128(b.A) * a.C - __int128(a.A) * b.C,
          __int128(a.A) * b.B - __int128(b.A) * a.B};
}

// A linear function of the pixel grid: value at the centre of pixel (ox + dx, oy + dy) is
// a0 + ax*dx + ay*dy. ax, ay are the constant increments ΔI_h and ΔI_v of METHODS.md §1.
// The row value is computed first and the pixel value from it, always in this order and
// with two roundings each (the build disables FMA contraction), so every SIMD target and
// the scalar reference get the same float for the same pixel.
struct Plane {
  float a0 = 0, ax = 0, ay = 0;
  float Row(int dy) const { return a0 + ay * float(dy); }
  float At(float row, int dx) const { return row + ax * float(dx); }
};

// The plane through the three points (px[i], py[i]) in pixels with values a[i], relative to
// origin pixel (ox, oy); invD = 1 / (twice the signed area in pixels²). METHODS.md §1,
//   D = ΔX_AC·ΔY_BC − ΔX_BC·ΔY_AC,  ΔI_h = (ΔI_AC·ΔY_BC − ΔI_BC·ΔY_AC) / D,  ΔI_v likewise,
// written relative to point 0 (the same plane). In double: the planes of slivers have large
// gradients whose cancellation float would lose. The caller passes invD because setup
// has it exactly from the integer area, while a split piece's corners are not snapped.
inline Plane PlaneThrough(const double px[3], const double py[3], double invD, const double a[3], int ox, int oy) {
  const double dx1 = px[1] - px[0], dy1 = py[1] - py[0];
  const double dx2 = px[2] - px[0], dy2 = py[2] - py[0];
  const double da1 = a[1] - a[0], da2 = a[2] - a[0];
  const double ax = (da1 * dy2 - da2 * dy1) * invD;
  const double ay = (da2 * dx1 - da1 * dx2) * invD;
  Plane p;
  p.ax = float(ax);
  p.ay = float(ay);
  p.a0 = float(a[0] + ax * (ox + 0.5 - px[0]) + ay * (oy + 0.5 - py[0]));
  return p;
}

// 1 / (twice the signed area) of three points in pixels, as PlaneThrough takes it.
inline double InverseDoubleArea(const double px[3], const double py[3]) {
  const double dx1 = px[1] - px[0], dy1 = py[1] - py[0];
  const double dx2 = px[2] - px[0], dy2 = py[2] - py[0];
  return 1.0 / (dx1 * dy2 - dx2 * dy1);
}

}  // namespace fastshade::raster
