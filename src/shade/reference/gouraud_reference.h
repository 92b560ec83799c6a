// The scalar references of flat shading and of the Gouraud methods (METHODS.md §1–§4): the
// float plane per pixel (reference, highlight's pieces, every method with perspective),
// and the accelerated methods one pixel at a time with the same integer arithmetic as
// their SIMD kernels (shade/gouraud_steps-inl.h, shade/sierpinski-inl.h), so both write
// the same bytes.
#pragma once

#include <cstdint>

#include "raster/sierpinski.h"
#include "shade/gouraud_fixed.h"
#include "shade/reference/reference_common.h"

namespace fastshade::shade::reference {

template <>
struct TileKernelReference<Method::kFace> {
  static uint64_t Shade(const FrameShading&, const raster::TileTriangles& tris, raster::TileBuffer* fb) {
    return ForEachReferenceSpan(
        tris, fb, [](const TriangleSetup&) {},
        [](const ReferenceSpan& span, int x0, int x1) {
          return span.Fill(x0, x1, [&](int) { return span.tri->flatColor; });
        });
  }
};

// The intensity plane per pixel, affine or divided by the 1/w plane.
template <>
struct TileKernelReference<Method::kGouraudReference> {
  static uint64_t Shade(const FrameShading& s, const raster::TileTriangles& tris, raster::TileBuffer* fb) {
    const bool persp = s.perspectiveCorrect;
    return ForEachReferenceSpan(
        tris, fb, [](const TriangleSetup&) {},
        [&](const ReferenceSpan& span, int x0, int x1) {
          return span.Fill(x0, x1, [&](int x) {
            return PackColor(ToByte(span.Attr(0, x, persp)), ToByte(span.Attr(1, x, persp)),
                             ToByte(span.Attr(2, x, persp)));
          });
        });
  }
};
template <>
struct TileKernelReference<Method::kHighlight> : TileKernelReference<Method::kGouraudReference> {};

// ---- the fixed-point methods ----

struct Fixed3 {
  FixedPlane p[3];
  explicit Fixed3(const TriangleSetup& tri) {
    for (int k = 0; k < 3; ++k) p[k] = MakeFixedPlane(tri.planes[k]);
  }
};

inline uint32_t FixedColor(const uint32_t v[3]) {
  return PackColor(FixedToByte(v[0]), FixedToByte(v[1]), FixedToByte(v[2]));
}

// increments: I_{x+1} = I_x + ΔI_h from I at x0.
inline uint64_t SpanIncrements(const TriangleSetup& tri, const Fixed3& f, int y, int x0, int x1, uint32_t* color,
                               float* depth) {
  const float zRow = tri.depth.Row(y - tri.oy);
  uint32_t v[3];
  for (int k = 0; k < 3; ++k) v[k] = FixedAt(f.p[k], x0 - tri.ox, y - tri.oy);
  uint64_t shaded = 0;
  for (int x = x0; x < x1; ++x) {
    shaded += DepthTestAndWrite(
        tri, zRow, x, [&] { return FixedColor(v); }, color, depth);
    for (int k = 0; k < 3; ++k) v[k] += f.p[k].ax;
  }
  return shaded;
}

// evenodd: streams e = I_1, I_3, ... and o = I_2 = I_1 + ΔI_h, I_4, ..., each + 2·ΔI_h.
inline uint64_t SpanEvenOdd(const TriangleSetup& tri, const Fixed3& f, int y, int x0, int x1, uint32_t* color,
                            float* depth) {
  const float zRow = tri.depth.Row(y - tri.oy);
  uint32_t e[3], o[3];
  for (int k = 0; k < 3; ++k) {
    e[k] = FixedAt(f.p[k], x0 - tri.ox, y - tri.oy);
    o[k] = e[k] + f.p[k].ax;
  }
  uint64_t shaded = 0;
  for (int x = x0; x < x1; x += 2) {
    shaded += DepthTestAndWrite(
        tri, zRow, x, [&] { return FixedColor(e); }, color, depth);
    if (x + 1 < x1)
      shaded += DepthTestAndWrite(
          tri, zRow, x + 1, [&] { return FixedColor(o); }, color, depth);
    for (int k = 0; k < 3; ++k) {
      e[k] += 2 * f.p[k].ax;
      o[k] += 2 * f.p[k].ax;
    }
  }
  return shaded;
}

// lanes with W = 8 from the aligned x below x0 (any W gives the same integers): lane i
// starts at I(xa) + i·ΔI_h and steps by W·ΔI_h.
inline uint64_t SpanLanes(const TriangleSetup& tri, const Fixed3& f, int y, int x0, int x1, uint32_t* color,
                          float* depth) {
  constexpr int W = 8;
  const float zRow = tri.depth.Row(y - tri.oy);
  const int xa = x0 & ~(W - 1);
  uint32_t lane[W][3];
  for (int i = 0; i < W; ++i)
    for (int k = 0; k < 3; ++k) lane[i][k] = FixedAt(f.p[k], xa - tri.ox, y - tri.oy) + uint32_t(i) * f.p[k].ax;
  uint64_t shaded = 0;
  for (int xv = xa; xv < x1; xv += W)
    for (int i = 0; i < W; ++i) {
      const int x = xv + i;
      if (x >= x0 && x < x1)
        shaded += DepthTestAndWrite(
            tri, zRow, x, [&] { return FixedColor(lane[i]); }, color, depth);
      for (int k = 0; k < 3; ++k) lane[i][k] += uint32_t(W) * f.p[k].ax;
    }
  return shaded;
}

// The span of a stepping method (sierpinski's own spans are lanes').
inline uint64_t SpanStepped(Method method, const TriangleSetup& tri, const Fixed3& f, int y, int x0, int x1,
                            uint32_t* color, float* depth) {
  switch (method) {
    case Method::kIncrements:
      return SpanIncrements(tri, f, y, x0, x1, color, depth);
    case Method::kEvenOdd:
      return SpanEvenOdd(tri, f, y, x0, x1, color, depth);
    default:
      return SpanLanes(tri, f, y, x0, x1, color, depth);
  }
}

template <Method M>
requires(M == Method::kIncrements || M == Method::kEvenOdd || M == Method::kLanes) struct TileKernelReference<M> {
  static uint64_t Shade(const FrameShading&, const raster::TileTriangles& tris, raster::TileBuffer* fb) {
    uint64_t shaded = 0;
    tris.ForEach([&](const TriangleSetup& tri, auto&& walk) {
      const Fixed3 f(tri);
      walk([&](int y, int x0, int x1) {
        shaded += SpanStepped(M, tri, f, y, x0, x1, fb->ColorRow(y), fb->DepthRow(y));
      });
    });
    return shaded;
  }
};

// Sierpinski: every pixel's value replayed from the T0 pixel it comes from; a triangle that
// falls back is shaded as lanes.
template <>
struct TileKernelReference<Method::kSierpinski> {
  static uint64_t Shade(const FrameShading&, const raster::TileTriangles& tris, raster::TileBuffer* fb) {
    const raster::TileRect& r = tris.rect;
    uint64_t shaded = 0;
    tris.ForEach([&](const TriangleSetup& tri, auto&& walk) {
      const Fixed3 f(tri);
      raster::SierpinskiSplit split;
      if (!raster::MakeSierpinskiSplit(tri, &split)) {
        walk([&](int y, int x0, int x1) { shaded += SpanLanes(tri, f, y, x0, x1, fb->ColorRow(y), fb->DepthRow(y)); });
        return;
      }
      raster::ForEachSierpinskiSpan<raster::kTileSize>(
          tri, split, r.x0, r.y0, r.x1, r.y1, [&](int y, int x0, int x1, int piece, int) {
            uint32_t* color = fb->ColorRow(y);
            float* depth = fb->DepthRow(y);
            const float zRow = tri.depth.Row(y - tri.oy);
            for (int x = x0; x < x1; ++x) {
              const uint32_t v[3] = {SierpinskiValue(f.p[0], split, tri.ox, tri.oy, piece, x, y),
                                     SierpinskiValue(f.p[1], split, tri.ox, tri.oy, piece, x, y),
                                     SierpinskiValue(f.p[2], split, tri.ox, tri.oy, piece, x, y)};
              shaded += DepthTestAndWrite(
                  tri, zRow, x, [&] { return FixedColor(v); }, color, depth);
            }
          });
    });
    return shaded;
  }
};

}  // namespace fastshade::shade::reference
