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

// The covered run of each row of a triangle, given by its edge functions, inside the
// columns [x0, x0 + width), row after row from row y0.
//
// For edge i, E(x0 + k, y) = E0(y) + stepX*k must be >= 0.
//   stepX > 0:  k >= ceil(-E0 / stepX)  = floor((-E0 + stepX - 1) / stepX)   (lower bound)
//   stepX < 0:  k <= floor(E0 / -stepX)                                      (upper bound)
//   stepX == 0: the whole row or nothing, by the sign of E0 (a stepper of d = 1 that
//               tracks E0 itself: its value is E0, its remainder stays 0).
// The row step is branch-free over all three edges, so that the steppers stay in
// registers and no data-dependent branch mispredicts (triangles of a few rows each are
// most of a dense mesh); its scalar meaning per edge:
//   lower: kLo = max(kLo, value);  upper: kHi = min(kHi, value + 1);
//   flat:  if (value < 0) kHi = 0.
class RowSpans {
 public:
  RowSpans(const EdgeSetup& e, int x0, int y0, int width) : x0_(x0), width_(width) {
    for (int i = 0; i < 3; ++i) {
      const int64_t e0 = e.e00[i] + e.stepX[i] * x0 + e.stepY[i] * y0;
      const int64_t sx = e.stepX[i], sy = e.stepY[i];
      if (sx > 0) {
        edge_[i] = FloorStepper(-e0 + sx - 1, sx, -sy);
        kind_[i] = 1;
      } else if (sx < 0) {
        edge_[i] = FloorStepper(e0, -sx, sy);
        kind_[i] = -1;
      } else {
        edge_[i] = FloorStepper(e0, 1, sy);
        kind_[i] = 0;
      }
    }
  }
  // The current row's run [*lo, *hi) (empty where *lo >= *hi), then a step to the next row.
  void Next(int* lo, int* hi) {
    int64_t kLo = 0, kHi = width_;
    for (int i = 0; i < 3; ++i) {
      const int64_t v = edge_[i].value();
      const int64_t l = kind_[i] > 0 ? v : int64_t{0};
      const int64_t h = kind_[i] < 0 ? v + 1 : (kind_[i] == 0 && v < 0 ? int64_t{0} : width_);
      kLo = std::max(kLo, l);
      kHi = std::min(kHi, h);
      edge_[i].Step();
    }
    *lo = x0_ + int(kLo);
    *hi = x0_ + int(kHi);
  }

 private:
  int x0_;
  int64_t width_;
  FloorStepper edge_[3];
  int kind_[3];  // +1 lower bound, -1 upper bound, 0 flat
};

// Calls span(y, x0, x1) for every row y in [y0, y1) of the rectangle [rx0, rx1) x [ry0,
// ry1) where the triangle covers pixels x0..x1-1 (x1 > x0), in increasing y.
template <class SpanFn>
inline void WalkSpans(const TriangleSetup& tri, int rx0, int ry0, int rx1, int ry1, SpanFn&& span) {
  const int x0 = std::max<int>(rx0, tri.minX), x1 = std::min<int>(rx1, tri.maxX);
  const int y0 = std::max<int>(ry0, tri.minY), y1 = std::min<int>(ry1, tri.maxY);
  if (x0 >= x1 || y0 >= y1) return;
  RowSpans rows(tri.edges, x0, y0, x1 - x0);
  for (int y = y0; y < y1; ++y) {
    int lo, hi;
    rows.Next(&lo, &hi);
    if (lo < hi) span(y, lo, hi);
  }
}

}  // namespace fastshade::raster
