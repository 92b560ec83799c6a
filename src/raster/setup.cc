#include "raster/setup.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace fastshade::raster {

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
  const int64_t bx0 = std::max<int64_t>(0, FirstCentreFrom(minXf));
  const int64_t by0 = std::max<int64_t>(0, FirstCentreFrom(minYf));
  const int64_t bx1 = std::min<int64_t>(width, CentresThrough(maxXf));
  const int64_t by1 = std::min<int64_t>(height, CentresThrough(maxYf));
  if (bx0 >= bx1 || by0 >= by1) return SetupResult::kOffscreen;
  out->minX = int32_t(bx0);
  out->minY = int32_t(by0);
  out->maxX = int32_t(bx1);
  out->maxY = int32_t(by1);

  // Edge i runs from vertex i+1 to vertex i+2, positive inside; centres exactly on an
  // edge go by the top-left rule.
  for (int i = 0; i < 3; ++i) {
    const int a = (i + 1) % 3, b = (i + 2) % 3;
    StoreEdge(EdgeLine::Through(x[a], y[a], x[b], y[b]), TieRule::kTopLeft, i, &out->edges);
  }

  // A triangle whose box holds at most 2x2 pixel centres is tested at them now, with the
  // rasterizer's inside test (every edge >= 0): one that covers none is dropped before its
  // planes are computed, stored and binned. Most triangles of a big model at thumbnail
  // size are such: at 800x600 a 1M-triangle sphere has ~0.5 pixels per front triangle.
  if (bx1 - bx0 <= 2 && by1 - by0 <= 2) {
    bool covers = false;
    for (int64_t py = by0; py < by1; ++py)
      for (int64_t px = bx0; px < bx1; ++px) covers |= Covers(out->edges, px, py);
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
  out->depth = PlaneThrough(px, py, invD, a, out->ox, out->oy);
  const bool perspective = options.perspectiveCorrect;
  const int first = backFacing && options.backOffset >= 0 ? options.backOffset : 0;
  const double sign = backFacing && options.negateBack ? -1.0 : 1.0;
  for (int k = 0; k < options.numPlanes; ++k) {
    for (int i = 0; i < 3; ++i)
      a[i] = sign * double(vIn[i].attr[first + k]) * (perspective ? vIn[i].invW : 1.0);
    out->planes[k] = PlaneThrough(px, py, invD, a, out->ox, out->oy);
  }
  if (perspective) {
    for (int i = 0; i < 3; ++i) a[i] = vIn[i].invW;
    out->planes[options.numPlanes] = PlaneThrough(px, py, invD, a, out->ox, out->oy);
  }
  out->flags = backFacing ? kBackFacing : 0;
  return SetupResult::kOk;
}

}  // namespace fastshade::raster
