#include "shade/reference/gouraud_reference.h"

#include "raster/sierpinski.h"
#include "shade/gouraud_method.h"
#include "shade/lighting.h"

namespace fastshade::shade {
namespace {

using raster::TriangleSetup;

struct Fixed3 {
  FixedPlane p[3];
  explicit Fixed3(const TriangleSetup& tri) {
    for (int k = 0; k < 3; ++k) p[k] = MakeFixedPlane(tri.planes[k]);
  }
};

// Depth test LESS (the first drawn wins a tie) and the write of one pixel, as every kernel.
inline bool DepthTestAndWrite(const TriangleSetup& tri, float zRow, int x, const uint32_t v[3], uint32_t* color,
                              float* depth) {
  const float z = tri.depth.At(zRow, x - tri.ox);
  if (!(z < depth[x])) return false;
  depth[x] = z;
  color[x] = PackColor(FixedToByte(v[0]), FixedToByte(v[1]), FixedToByte(v[2]));
  return true;
}

// increments: I_{x+1} = I_x + ΔI_h from I at x0.
uint64_t SpanIncrements(const TriangleSetup& tri, const Fixed3& f, int y, int x0, int x1, uint32_t* color,
                        float* depth) {
  const float zRow = tri.depth.Row(y - tri.oy);
  uint32_t v[3];
  for (int k = 0; k < 3; ++k) v[k] = FixedAt(f.p[k], x0 - tri.ox, y - tri.oy);
  uint64_t shaded = 0;
  for (int x = x0; x < x1; ++x) {
    shaded += DepthTestAndWrite(tri, zRow, x, v, color, depth);
    for (int k = 0; k < 3; ++k) v[k] += f.p[k].ax;
  }
  return shaded;
}

// evenodd: streams e = I_1, I_3, ... and o = I_2 = I_1 + ΔI_h, I_4, ..., each + 2·ΔI_h.
uint64_t SpanEvenOdd(const TriangleSetup& tri, const Fixed3& f, int y, int x0, int x1, uint32_t* color,
                     float* depth) {
  const float zRow = tri.depth.Row(y - tri.oy);
  uint32_t e[3], o[3];
  for (int k = 0; k < 3; ++k) {
    e[k] = FixedAt(f.p[k], x0 - tri.ox, y - tri.oy);
    o[k] = e[k] + f.p[k].ax;
  }
  uint64_t shaded = 0;
  for (int x = x0; x < x1; x += 2) {
    shaded += DepthTestAndWrite(tri, zRow, x, e, color, depth);
    if (x + 1 < x1) shaded += DepthTestAndWrite(tri, zRow, x + 1, o, color, depth);
    for (int k = 0; k < 3; ++k) {
      e[k] += 2 * f.p[k].ax;
      o[k] += 2 * f.p[k].ax;
    }
  }
  return shaded;
}

// lanes with W = 8 from the aligned x below x0 (any W gives the same integers): lane i
// starts at I(xa) + i·ΔI_h and steps by W·ΔI_h.
uint64_t SpanLanes(const TriangleSetup& tri, const Fixed3& f, int y, int x0, int x1, uint32_t* color,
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
      if (x >= x0 && x < x1) shaded += DepthTestAndWrite(tri, zRow, x, lane[i], color, depth);
      for (int k = 0; k < 3; ++k) lane[i][k] += uint32_t(W) * f.p[k].ax;
    }
  return shaded;
}

uint64_t SpanFor(GouraudMethod method, const TriangleSetup& tri, const Fixed3& f, int y, int x0, int x1,
                 uint32_t* color, float* depth) {
  switch (method) {
    case GouraudMethod::kIncrements: return SpanIncrements(tri, f, y, x0, x1, color, depth);
    case GouraudMethod::kEvenOdd: return SpanEvenOdd(tri, f, y, x0, x1, color, depth);
    default: return SpanLanes(tri, f, y, x0, x1, color, depth);
  }
}

}  // namespace

uint64_t ShadeGouraudSpanReference(GouraudMethod method, const TriangleSetup& tri, int y, int x0, int x1,
                                   uint32_t* color, float* depth) {
  if (method != GouraudMethod::kReference && method != GouraudMethod::kHighlight) return SpanFor(method, tri, Fixed3(tri), y, x0, x1, color, depth);
  // The float plane per pixel, as src/shade/reference/tile_reference.cc.
  const int dy = y - tri.oy;
  const float zRow = tri.depth.Row(dy);
  const float row[3] = {tri.planes[0].Row(dy), tri.planes[1].Row(dy), tri.planes[2].Row(dy)};
  uint64_t shaded = 0;
  for (int x = x0; x < x1; ++x) {
    const int dx = x - tri.ox;
    const float z = tri.depth.At(zRow, dx);
    if (!(z < depth[x])) continue;
    depth[x] = z;
    color[x] = PackColor(ToByte(tri.planes[0].At(row[0], dx)), ToByte(tri.planes[1].At(row[1], dx)),
                         ToByte(tri.planes[2].At(row[2], dx)));
    ++shaded;
  }
  return shaded;
}

}  // namespace fastshade::shade

namespace fastshade::render {

uint64_t ShadeTileGouraudReference(const TileContext& ctx, const TileRect& r, int tile, TileBuffer* fb) {
  using namespace shade;
  const GouraudMethod method = ctx.shading->gouraudMethod;
  uint64_t shaded = 0;
  ForEachTileTriangle(ctx, r, tile, [&](const raster::TriangleSetup& tri, auto&& walk) {
    const Fixed3 f(tri);
    raster::SierpinskiSplit split;
    if (method != GouraudMethod::kSierpinski || !raster::MakeSierpinskiSplit(tri, &split)) {
      // The stepping methods, and sierpinski's fallback (shaded as lanes).
      walk([&](int y, int x0, int x1) { shaded += SpanFor(method, tri, f, y, x0, x1, fb->ColorRow(y), fb->DepthRow(y)); });
      return;
    }
    // Sierpinski: every pixel's value replayed from the T0 pixel it comes from.
    raster::ForEachSierpinskiSpan<kTileSize>(tri, split, r.x0, r.y0, r.x1, r.y1,
                                             [&](int y, int x0, int x1, int piece, int) {
      uint32_t* color = fb->ColorRow(y);
      float* depth = fb->DepthRow(y);
      const float zRow = tri.depth.Row(y - tri.oy);
      for (int x = x0; x < x1; ++x) {
        const uint32_t v[3] = {SierpinskiValue(f.p[0], split, tri.ox, tri.oy, piece, x, y),
                               SierpinskiValue(f.p[1], split, tri.ox, tri.oy, piece, x, y),
                               SierpinskiValue(f.p[2], split, tri.ox, tri.oy, piece, x, y)};
        shaded += DepthTestAndWrite(tri, zRow, x, v, color, depth);
      }
    });
  });
  return shaded;
}

}  // namespace fastshade::render
