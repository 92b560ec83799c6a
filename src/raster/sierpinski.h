// The first-order Sierpinski split of METHODS.md §2 on the exact pixel grid: which pixels
// of a triangle come from one traversal of its top corner sub-triangle T0, replayed onto
// the two other corners by integer translation and onto the middle one by point
// reflection, and which pixels are left over for the ordinary path. Integer only, shared by
// the SIMD tile worker and the scalar reference.
//
// How the split is chosen. Joining the true edge midpoints gives sub-triangles that are
// translates of each other by (B−A)/2 and (C−A)/2, which are almost never whole pixels, and
// a translate by a fraction of a pixel covers different pixel centres, so replaying T0's
// pixels would leave holes and double pixels. Instead the split is made on a nearby
// lattice-friendly triangle T' = (P, P + 2·t1, P + 2·t2):
//   t1 = round((B − A)/2), t2 = round((C − A)/2)   whole pixels,
//   P  = A rounded to the nearest half pixel,
// so that the midpoints P + t1, P + t2, P + t1 + t2 are exact, the corner pieces
// T0 = (P, P+t1, P+t2), T0 + t1, T0 + t2 are whole-pixel translates (same pixel sets
// shifted, the top-left rule is translation invariant), and the middle piece, T0 turned
// by 180° about (2P + t1 + t2)/2, maps pixel centres onto pixel centres because 2P is
// whole. Turning reverses every edge, so a centre exactly on an edge of T0 changes owner:
// the middle piece is T0's traversal with the opposite tie rule (bottom-right instead of
// top-left), which reproduces its own top-left pixels exactly. The four pieces share their
// edges, so under the fill rule they cover the pixels of T' exactly once.
//
// Leftover pixels. T' differs from the triangle by up to about a pixel at the vertices
// (the rounding of t1, t2, P), so replayed pixels are kept only where they are pixels of the
// triangle (its own exact row spans, clipped per row), and the pixels of the triangle that
// T' misses (thin strips along the edges, up to one pixel wide) are shaded by the ordinary
// path. Each pixel of the triangle is thus written exactly once: by its piece if it is in
// T', else as a leftover. Fallback: where t1 × t2 is not a proper triangle of the same
// orientation (tiny triangles, where a half edge rounds to zero or parallel), the whole
// triangle takes the ordinary path, and the caller counts it.
//
// Tiles: a tile worker walks T0 over the preimages of its own tile under the four maps
// (one walk when they overlap enough, as for triangles inside one tile; one per piece
// otherwise) and writes only inside its tile.
#pragma once

#include <algorithm>
#include <cstdint>

#include "raster/setup.h"
#include "raster/span_walker.h"

namespace fastshade::raster {

struct SierpinskiSplit {
  int tx[3], ty[3];    // piece k = 0, 1, 2: T0 pixel (x, y) -> (x + tx[k], y + ty[k])
  int cx, cy;          // piece 3: T0 pixel (x, y) -> (cx - 1 - x, cy - 1 - y)
  EdgeSetup t0;        // T0, top-left rule (pieces 0..2)
  EdgeSetup t0Turned;  // T0, opposite tie rule (piece 3)
  EdgeSetup whole;     // T', the union of the pieces, top-left rule
  int t0Box[4];        // T0's pixel bounding box [x0, x1) x [y0, y1)
};

// Edge functions of a triangle with vertices in 1/256 pixel, ordered as setup orders them
// (positive area in y-down coordinates), with the given tie rule.
inline void MakeEdges(const int64_t x[3], const int64_t y[3], TieRule rule, EdgeSetup* e) {
  for (int i = 0; i < 3; ++i) {
    const int a = (i + 1) % 3, b = (i + 2) % 3;
    StoreEdge(EdgeLine::Through(x[a], y[a], x[b], y[b]), rule, i, e);
  }
}

// Where edge lines a and b meet, exactly: a vertex of the triangle, a lattice point. In 64
// bits where the products fit (|A|, |B| < 2^20 and |C| < 2^41: vertices within 2048 pixels
// of the origin), else Intersect's 128.
inline void MeetingPoint(const EdgeLine& a, const EdgeLine& b, int64_t* x, int64_t* y) {
  auto small = [](int64_t v, int bits) { return v > -(int64_t(1) << bits) && v < (int64_t(1) << bits); };
  if (small(a.A, 20) && small(b.A, 20) && small(a.B, 20) && small(b.B, 20) && small(a.C, 41) && small(b.C, 41)) {
    const int64_t det = a.A * b.B - b.A * a.B;
    *x = (a.B * b.C - b.B * a.C) / det;
    *y = (b.A * a.C - a.A * b.C) / det;
    return;
  }
  const LineIntersection p = Intersect(a, b);
  *x = int64_t(p.nx / p.det);
  *y = int64_t(p.ny / p.det);
}

// The snapped vertices (1/256 pixel) of a set-up triangle, in setup's order, recovered
// exactly from its edge functions: vertex j is where edges j+1 and j+2 meet.
inline void TriangleVertices(const TriangleSetup& tri, int64_t x[3], int64_t y[3]) {
  const EdgeLine l[3] = {LoadEdge(tri.edges, 0), LoadEdge(tri.edges, 1), LoadEdge(tri.edges, 2)};
  for (int j = 0; j < 3; ++j) MeetingPoint(l[(j + 1) % 3], l[(j + 2) % 3], &x[j], &y[j]);
}

// Chooses the split (see the top of this file); false where the triangle must fall back.
inline bool MakeSierpinskiSplit(const TriangleSetup& tri, SierpinskiSplit* s) {
  const int64_t S = kSubpixel;
  // The edges are the vertex differences: edge 2 runs from vertex 0 to 1, edge 1 from 2 to
  // 0, so v1 − v0 = (B2, −A2) and v2 − v0 = (−B1, A1) (A = stepX/256, B = stepY/256).
  const int64_t d1x = tri.edges.stepY[2] / S, d1y = -tri.edges.stepX[2] / S;
  const int64_t d2x = -tri.edges.stepY[1] / S, d2y = tri.edges.stepX[1] / S;
  // Half edges rounded to whole pixels; the fallback test needs nothing more.
  const int64_t t1x = FloorDiv(d1x + S, 2 * S), t1y = FloorDiv(d1y + S, 2 * S);
  const int64_t t2x = FloorDiv(d2x + S, 2 * S), t2y = FloorDiv(d2y + S, 2 * S);
  if (t1x * t2y - t2x * t1y <= 0) return false;  // degenerate or turned over
  // Vertex 0 (A), rounded to half pixels.
  int64_t x0, y0;
  MeetingPoint(LoadEdge(tri.edges, 1), LoadEdge(tri.edges, 2), &x0, &y0);
  const int64_t px = FloorDiv(x0 + S / 4, S / 2) * (S / 2), py = FloorDiv(y0 + S / 4, S / 2) * (S / 2);
  const int64_t t0x[3] = {px, px + t1x * S, px + t2x * S}, t0y[3] = {py, py + t1y * S, py + t2y * S};
  const int64_t wx[3] = {px, px + 2 * t1x * S, px + 2 * t2x * S}, wy[3] = {py, py + 2 * t1y * S, py + 2 * t2y * S};
  MakeEdges(t0x, t0y, TieRule::kTopLeft, &s->t0);
  MakeEdges(t0x, t0y, TieRule::kBottomRight, &s->t0Turned);
  MakeEdges(wx, wy, TieRule::kTopLeft, &s->whole);
  s->tx[0] = 0, s->ty[0] = 0;
  s->tx[1] = int(t1x), s->ty[1] = int(t1y);
  s->tx[2] = int(t2x), s->ty[2] = int(t2y);
  s->cx = int(2 * px / S + t1x + t2x);
  s->cy = int(2 * py / S + t1y + t2y);
  // Pixel centres k*256 + 128 inside [min, max] of T0's vertices.
  const int64_t minX = std::min({t0x[0], t0x[1], t0x[2]}), maxX = std::max({t0x[0], t0x[1], t0x[2]});
  const int64_t minY = std::min({t0y[0], t0y[1], t0y[2]}), maxY = std::max({t0y[0], t0y[1], t0y[2]});
  s->t0Box[0] = int(FirstCentreFrom(minX));
  s->t0Box[1] = int(FirstCentreFrom(minY));
  s->t0Box[2] = int(CentresThrough(maxX));
  s->t0Box[3] = int(CentresThrough(maxY));
  return true;
}

// Calls span(y, x0, x1, piece, srcY) for the pixels of `tri` inside the rectangle
// [rx0, rx1) x [ry0, ry1) (at most kMaxRows rows), every pixel exactly once, in runs:
//   piece 0..2: run of T0's row srcY translated by (tx, ty)[piece];
//   piece 3:    run of T0's row srcY turned about the centre (row cy - 1 - srcY);
//   piece 4:    leftover run (in the triangle, not in T'), srcY = y.
// Returns the rows of T0 walked (the traversal's cost).
template <int kMaxRows, class SpanFn>
int ForEachSierpinskiSpan(const TriangleSetup& tri, const SierpinskiSplit& s, int rx0, int ry0, int rx1, int ry1,
                          SpanFn&& span) {
  const int x0 = std::max<int>(rx0, tri.minX), x1 = std::min<int>(rx1, tri.maxX);
  const int y0 = std::max<int>(ry0, tri.minY), y1 = std::min<int>(ry1, tri.maxY);
  if (x0 >= x1 || y0 >= y1) return 0;
  const int rows = y1 - y0;
  // The triangle's own runs and T''s, row by row.
  int lo[kMaxRows], hi[kMaxRows];
  {
    RowSpans<RowStep::kByKind> own(tri.edges, x0, y0, x1 - x0), whole(s.whole, x0, y0, x1 - x0);
    for (int j = 0; j < rows; ++j) {
      int wlo, whi;
      own.Next(&lo[j], &hi[j]);
      whole.Next(&wlo, &whi);
      if (lo[j] >= hi[j]) continue;
      if (wlo >= whi) {
        span(y0 + j, lo[j], hi[j], 4, y0 + j);
        continue;
      }
      if (lo[j] < std::min(hi[j], wlo)) span(y0 + j, lo[j], std::min(hi[j], wlo), 4, y0 + j);
      if (std::max(lo[j], whi) < hi[j]) span(y0 + j, std::max(lo[j], whi), hi[j], 4, y0 + j);
    }
  }
  // A run [a, b) of T0's row sy goes to `piece`, clipped to the triangle's run there.
  auto emit = [&](int piece, int sy, int a, int b) {
    int ty, ta, tb;
    if (piece < 3) {
      ty = sy + s.ty[piece], ta = a + s.tx[piece], tb = b + s.tx[piece];
    } else {
      ty = s.cy - 1 - sy, ta = s.cx - b, tb = s.cx - a;
    }
    const int j = ty - y0;
    if (j < 0 || j >= rows) return;
    ta = std::max(ta, lo[j]);
    tb = std::min(tb, hi[j]);
    if (ta < tb) span(ty, ta, tb, piece, sy);
  };
  // Preimages of the rectangle in T0's coordinates, clipped to T0's box.
  int pre[4][4];
  int64_t sumArea = 0;
  int u[4] = {s.t0Box[2], s.t0Box[3], s.t0Box[0], s.t0Box[1]};  // union box, empty
  for (int k = 0; k < 4; ++k) {
    int* p = pre[k];
    if (k < 3) {
      p[0] = x0 - s.tx[k], p[1] = y0 - s.ty[k], p[2] = x1 - s.tx[k], p[3] = y1 - s.ty[k];
    } else {
      p[0] = s.cx - x1, p[1] = s.cy - y1, p[2] = s.cx - x0, p[3] = s.cy - y0;
    }
    p[0] = std::max(p[0], s.t0Box[0]), p[1] = std::max(p[1], s.t0Box[1]);
    p[2] = std::min(p[2], s.t0Box[2]), p[3] = std::min(p[3], s.t0Box[3]);
    if (p[0] >= p[2] || p[1] >= p[3]) {
      p[2] = p[0], p[3] = p[1];
      continue;
    }
    sumArea += int64_t(p[2] - p[0]) * (p[3] - p[1]);
    u[0] = std::min(u[0], p[0]), u[1] = std::min(u[1], p[1]);
    u[2] = std::max(u[2], p[2]), u[3] = std::max(u[3], p[3]);
  }
  if (sumArea == 0) return 0;
  int walked = 0;
  if (int64_t(u[2] - u[0]) * (u[3] - u[1]) <= sumArea) {
    // One traversal of T0 for all four pieces (both tie rules stepped together).
    RowSpans<RowStep::kByKind> tl(s.t0, u[0], u[1], u[2] - u[0]), turned(s.t0Turned, u[0], u[1], u[2] - u[0]);
    for (int sy = u[1]; sy < u[3]; ++sy, ++walked) {
      int a, b, c, d;
      tl.Next(&a, &b);
      turned.Next(&c, &d);
      if (a < b)
        for (int k = 0; k < 3; ++k) emit(k, sy, a, b);
      if (c < d) emit(3, sy, c, d);
    }
    return walked;
  }
  // The preimages lie apart (a triangle over many tiles): one walk per piece.
  for (int k = 0; k < 4; ++k) {
    const int* p = pre[k];
    if (p[0] >= p[2]) continue;
    RowSpans<RowStep::kByKind> walk(k < 3 ? s.t0 : s.t0Turned, p[0], p[1], p[2] - p[0]);
    for (int sy = p[1]; sy < p[3]; ++sy, ++walked) {
      int a, b;
      walk.Next(&a, &b);
      if (a < b) emit(k, sy, a, b);
    }
  }
  return walked;
}

}  // namespace fastshade::raster
