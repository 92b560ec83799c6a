// Walks the rows of a triangle inside a rectangle and hands each covered span to a
// callback. Exact: each edge's first or last covered pixel per row comes from one integer
// division at the first row and then an exact quotient/remainder step per row (a
// Bresenham-style DDA), never from floating point.
#pragma once

#include <algorithm>
#include <cstdint>

#include "raster/setup.h"

namespace fastshade::raster {

// floor(m / d) for d > 0, stepped exactly as m changes by a constant each row.
class FloorStepper {
 public:
  FloorStepper() = default;
  FloorStepper(int64_t m, int64_t d, int64_t deltaPerRow) : d_(d) {
    Split(m, &q_, &r_);
    Split(deltaPerRow, &qStep_, &rStep_);
  }
  int64_t value() const { return q_; }
  void Step() {
    // (q, r) + (qStep, rStep) with 0 <= r < d kept: scalar meaning q = floor(m / d).
    // Branch-free (the carry is data-dependent): if (r >= d) { r -= d; q += 1; }
    r_ += rStep_;
    const bool carry = r_ >= d_;
    q_ += qStep_ + int64_t{carry};
    r_ -= carry ? d_ : 0;
  }

 private:
  void Split(int64_t m, int64_t* q, int64_t* r) const {
    int64_t qq = m / d_, rr = m % d_;
    if (rr < 0) {
      rr += d_;
      qq -= 1;
    }
    *q = qq;
    *r = rr;
  }
  int64_t q_ = 0, r_ = 0, d_ = 1, qStep_ = 0, rStep_ = 0;
};

// Calls span(y, x0, x1) for every row y in [y0, y1) of the rectangle [rx0, rx1) x [ry0,
// ry1) where the triangle covers pixels x0..x1-1 (x1 > x0), in increasing y.
template <class SpanFn>
inline void WalkSpans(const TriangleSetup& tri, int rx0, int ry0, int rx1, int ry1, SpanFn&& span) {
  const int x0 = std::max<int>(rx0, tri.minX), x1 = std::min<int>(rx1, tri.maxX);
  const int y0 = std::max<int>(ry0, tri.minY), y1 = std::min<int>(ry1, tri.maxY);
  if (x0 >= x1 || y0 >= y1) return;
  const int64_t width = x1 - x0;

  // For edge i, E(x0 + k, y) = E0(y) + stepX*k must be >= 0.
  //   stepX > 0:  k >= ceil(-E0 / stepX)  = floor((-E0 + stepX - 1) / stepX)   (lower bound)
  //   stepX < 0:  k <= floor(E0 / -stepX)                                      (upper bound)
  //   stepX == 0: the whole row or nothing, by the sign of E0 (a stepper of d = 1 that
  //               tracks E0 itself: its value is E0, its remainder stays 0).
  // The row loop is branch-free over all three edges, so that the steppers stay in
  // registers and no data-dependent branch mispredicts (with small triangles, a few rows
  // each, the walk was a fifth of a Gouraud frame); its scalar meaning per edge:
  //   lower: kLo = max(kLo, value);  upper: kHi = min(kHi, value + 1);
  //   flat:  if (value < 0) kHi = 0.
  FloorStepper edge[3];
  int kind[3];  // +1 lower bound, -1 upper bound, 0 flat
  for (int i = 0; i < 3; ++i) {
    const int64_t e0 = tri.edges.e00[i] + tri.edges.stepX[i] * x0 + tri.edges.stepY[i] * y0;
    const int64_t sx = tri.edges.stepX[i], sy = tri.edges.stepY[i];
    if (sx > 0) {
      edge[i] = FloorStepper(-e0 + sx - 1, sx, -sy);
      kind[i] = 1;
    } else if (sx < 0) {
      edge[i] = FloorStepper(e0, -sx, sy);
      kind[i] = -1;
    } else {
      edge[i] = FloorStepper(e0, 1, sy);
      kind[i] = 0;
    }
  }
  for (int y = y0; y < y1; ++y) {
    int64_t kLo = 0, kHi = width;  // [kLo, kHi)
    for (int i = 0; i < 3; ++i) {
      const int64_t v = edge[i].value();
      const int64_t lo = kind[i] > 0 ? v : int64_t{0};
      const int64_t hi = kind[i] < 0 ? v + 1 : (kind[i] == 0 && v < 0 ? int64_t{0} : width);
      kLo = std::max(kLo, lo);
      kHi = std::min(kHi, hi);
      edge[i].Step();
    }
    if (kLo < kHi) span(y, x0 + int(kLo), x0 + int(kHi));
  }
}

}  // namespace fastshade::raster
