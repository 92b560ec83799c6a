#include "raster/setup.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace fastshade::raster {
namespace {

// floor(a / b) for b > 0.
int64_t FloorDiv(int64_t a, int64_t b) {
  int64_t q = a / b;
  if ((a % b) != 0 && a < 0) --q;
  return q;
}

// Attribute plane from three vertices at exact (snapped) positions, METHODS.md §1:
//   D = ΔX_AC·ΔY_BC − ΔX_BC·ΔY_AC,  ΔI_h = (ΔI_AC·ΔY_BC − ΔI_BC·ΔY_AC) / D,  ΔI_v likewise,
// written here relative to vertex 0 (the same plane). In double: the planes of slivers
// have large gradients whose cancellation float would lose.
Plane ComputePlane(const double px[3], const double py[3], double invD, const double a[3],
                   int ox, int oy) {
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

}  // namespace

SetupResult SetupTriangle(const ScreenVertex vIn[3], int width, int height,
                          const SetupOptions& options, TriangleSetup* out) {
  // Clipping keeps vertices in the guard band, but float overflow while clipping a
  // pathological triangle (coordinates near FLT_MAX, w underflowing) can produce inf or
  // NaN (found by fuzzing: tests/test_robustness.cc, FuzzRegressions). Such a triangle is
  // dropped: its fixed-point edges would overflow.
  for (int i = 0; i < 3; ++i) {
    if (!(InSetupRange(vIn[i]) && std::isfinite(vIn[i].z) && std::isfinite(vIn[i].invW)))
      return SetupResult::kDegenerate;
  }
  int64_t X[3], Y[3];
  const int64_t area2 = SnappedArea2(vIn, X, Y);
  if (area2 == 0) return SetupResult::kDegenerate;
  const bool backFacing = area2 > 0;
  if (options.cullBack && backFacing) return SetupResult::kCulled;

  // Order the vertices so that every edge function is positive inside.
  int order[3] = {0, 1, 2};
  if (area2 < 0) std::swap(order[1], order[2]);
  int64_t x[3], y[3];
  for (int i = 0; i < 3; ++i) {
    x[i] = X[order[i]];
    y[i] = Y[order[i]];
  }

  // Bounding box of pixel centres (k*256 + 128) inside [min, max], clamped to the image.
  const int64_t minXf = std::min({x[0], x[1], x[2]}), maxXf = std::max({x[0], x[1], x[2]});
  const int64_t minYf = std::min({y[0], y[1], y[2]}), maxYf = std::max({y[0], y[1], y[2]});
  const int64_t half = kSubpixel / 2;
  const int64_t bx0 = std::max<int64_t>(0, FloorDiv(minXf - half + kSubpixel - 1, kSubpixel));
  const int64_t by0 = std::max<int64_t>(0, FloorDiv(minYf - half + kSubpixel - 1, kSubpixel));
  const int64_t bx1 = std::min<int64_t>(width, FloorDiv(maxXf - half, kSubpixel) + 1);
  const int64_t by1 = std::min<int64_t>(height, FloorDiv(maxYf - half, kSubpixel) + 1);
  if (bx0 >= bx1 || by0 >= by1) return SetupResult::kOffscreen;
  out->minX = int32_t(bx0);
  out->minY = int32_t(by0);
  out->maxX = int32_t(bx1);
  out->maxY = int32_t(by1);

  // Edge i runs from vertex i+1 to vertex i+2: E(P) = A*Px + B*Py + C with A = Ya - Yb,
  // B = Xb - Xa. Top-left rule (y down): a left edge has A > 0, a top edge A == 0, B > 0;
  // pixels exactly on other edges are left out (bias 1).
  for (int i = 0; i < 3; ++i) {
    const int a = (i + 1) % 3, b = (i + 2) % 3;
    const int64_t A = y[a] - y[b], B = x[b] - x[a];
    const int64_t C = -(A * x[a] + B * y[a]);
    const bool topLeft = A > 0 || (A == 0 && B > 0);
    out->edges.e00[i] = A * half + B * half + C - (topLeft ? 0 : 1);
    out->edges.stepX[i] = A * kSubpixel;
    out->edges.stepY[i] = B * kSubpixel;
  }

  // A triangle whose box holds at most 2x2 pixel centres is tested at them now, with the
  // rasterizer's inside test (every edge >= 0): one that covers none is dropped before its
  // planes are computed, stored and binned. Most triangles of a big model at thumbnail
  // size are such: at 800x600 a 1M-triangle sphere has ~0.5 pixels per front triangle.
  if (bx1 - bx0 <= 2 && by1 - by0 <= 2) {
    bool covers = false;
    for (int64_t py = by0; py < by1; ++py) {
      for (int64_t px = bx0; px < bx1; ++px) {
        bool inside = true;
        for (int i = 0; i < 3; ++i)
          inside &= out->edges.e00[i] + out->edges.stepX[i] * px + out->edges.stepY[i] * py >= 0;
        covers |= inside;
      }
    }
    if (!covers) return SetupResult::kNoPixels;
  }

  // Planes from the snapped positions, so they agree with the pixels actually covered.
  double px[3], py[3];
  for (int i = 0; i < 3; ++i) {
    px[i] = double(X[i]) / kSubpixel;
    py[i] = double(Y[i]) / kSubpixel;
  }
  const double invD = double(kSubpixel) * double(kSubpixel) / double(area2);
  out->ox = out->minX;
  out->oy = out->minY;
  double a[3];
  for (int i = 0; i < 3; ++i) a[i] = vIn[i].z;
  out->depth = ComputePlane(px, py, invD, a, out->ox, out->oy);
  const bool perspective = options.perspectiveCorrect;
  const int first = backFacing && options.backOffset >= 0 ? options.backOffset : 0;
  const double sign = backFacing && options.negateBack ? -1.0 : 1.0;
  for (int k = 0; k < options.numPlanes; ++k) {
    for (int i = 0; i < 3; ++i)
      a[i] = sign * double(vIn[i].attr[first + k]) * (perspective ? vIn[i].invW : 1.0);
    out->planes[k] = ComputePlane(px, py, invD, a, out->ox, out->oy);
  }
  if (perspective) {
    for (int i = 0; i < 3; ++i) a[i] = vIn[i].invW;
    out->planes[options.numPlanes] = ComputePlane(px, py, invD, a, out->ox, out->oy);
  }
  out->flags = backFacing ? kBackFacing : 0;
  return SetupResult::kOk;
}

}  // namespace fastshade::raster
