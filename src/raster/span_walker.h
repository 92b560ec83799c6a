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

// How RowSpans steps to the next row; the same runs either way. kBranchFree takes every
// edge through selects, so no data-dependent branch mispredicts: the span walker's, where a
// tile sees many triangles of a few rows each. kByKind runs over the edges grouped by
// kind, two or three short loops: long walks of large triangles (the Sierpinski
// traversal), where those loops predict well and the selects would be the extra work.
enum class RowStep : uint8_t { kBranchFree, kByKind };

// The covered run of each row of a triangle, given by its edge functions, inside the
// columns [x0, x0 + width), row after row from row y0.
//
// For edge i, E(x0 + k, y) = E0(y) + stepX*k must be >= 0.
//   stepX > 0:  k >= ceil(-E0 / stepX)  = floor((-E0 + stepX - 1) / stepX)   (lower bound)
//   stepX < 0:  k <= floor(E0 / -stepX)                                      (upper bound)
//   stepX == 0: the whole row or nothing, by the sign of E0 (a stepper of d = 1 that
//               tracks E0 itself: its value is E0, its remainder stays 0).
// Per edge and row, in scalar form:
//   lower: kLo = max(kLo, value);  upper: kHi = min(kHi, value + 1);
//   flat:  if (value < 0) kHi = 0.
template <RowStep kStep = RowStep::kBranchFree>
class RowSpans {
 public:
  RowSpans(const EdgeSetup& e, int x0, int y0, int width) : x0_(x0), width_(width) {
    for (int i = 0; i < 3; ++i) {
      const int64_t e0 = e.e00[i] + e.stepX[i] * x0 + e.stepY[i] * y0;
      const int64_t sx = e.stepX[i], sy = e.stepY[i];
      const int kind = sx > 0 ? kLower : sx < 0 ? kUpper : kFlat;
      const FloorStepper stepper = kind == kLower   ? FloorStepper(-e0 + sx - 1, sx, -sy)
                                   : kind == kUpper ? FloorStepper(e0, -sx, sy)
                                                    : FloorStepper(e0, 1, sy);  // its value is E0
      if constexpr (kStep == RowStep::kBranchFree) {
        edge_[i] = stepper;
        kind_[i] = kind;
      } else if (kind == kLower) {
        lower_[numLower_++] = stepper;
      } else if (kind == kUpper) {
        upper_[numUpper_++] = stepper;
      } else {
        flatE_[numFlat_] = e0;  // a flat edge's value is E0 itself, stepped by stepY
        flatStep_[numFlat_++] = sy;
      }
    }
  }
  // The current row's run [*lo, *hi) (empty where *lo >= *hi), then a step to the next row.
  void Next(int* lo, int* hi) {
    int64_t kLo = 0, kHi = width_;
    if constexpr (kStep == RowStep::kBranchFree) {
      for (int i = 0; i < 3; ++i) {
        const int64_t v = edge_[i].value();
        const int64_t l = kind_[i] == kLower ? v : int64_t{0};
        const int64_t h = kind_[i] == kUpper ? v + 1 : (kind_[i] == kFlat && v < 0 ? int64_t{0} : width_);
        kLo = std::max(kLo, l);
        kHi = std::min(kHi, h);
        edge_[i].Step();
      }
    } else {
      for (int i = 0; i < numLower_; ++i) kLo = std::max(kLo, lower_[i].value()), lower_[i].Step();
      for (int i = 0; i < numUpper_; ++i) kHi = std::min(kHi, upper_[i].value() + 1), upper_[i].Step();
      for (int i = 0; i < numFlat_; ++i) {
        if (flatE_[i] < 0) kHi = 0;
        flatE_[i] += flatStep_[i];
      }
    }
    *lo = x0_ + int(kLo);
    *hi = x0_ + int(kHi);
  }

 private:
  enum Kind { kLower, kUpper, kFlat };
  int x0_;
  int64_t width_;
  // kBranchFree: the three edges and their kinds.
  FloorStepper edge_[3];
  int kind_[3] = {};
  // kByKind: the edges grouped (a flat edge is its E0, stepped by stepY).
  FloorStepper lower_[3], upper_[3];
  int numLower_ = 0, numUpper_ = 0, numFlat_ = 0;
  int64_t flatE_[3] = {}, flatStep_[3] = {};
};

// Calls span(y, x0, x1) for every row y in [y0, y1) of the rectangle [rx0, rx1) x [ry0,
// ry1) where the triangle covers pixels x0..x1-1 (x1 > x0), in increasing y.
template <class SpanFn>
inline void WalkSpans(const TriangleSetup& tri, int rx0, int ry0, int rx1, int ry1, SpanFn&& span) {
  const int x0 = std::max<int>(rx0, tri.minX), x1 = std::min<int>(rx1, tri.maxX);
  const int y0 = std::max<int>(ry0, tri.minY), y1 = std::min<int>(ry1, tri.maxY);
  if (x0 >= x1 || y0 >= y1) return;
  RowSpans<RowStep::kBranchFree> rows(tri.edges, x0, y0, x1 - x0);
  for (int y = y0; y < y1; ++y) {
    int lo, hi;
    rows.Next(&lo, &hi);
    if (lo < hi) span(y, lo, hi);
  }
}

}  // namespace fastshade::raster
