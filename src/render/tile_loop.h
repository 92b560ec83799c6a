// The work of one tile, shared by the SIMD tile worker and the scalar reference: clear,
// then every binned triangle in submission order, row by row, span by span.
#pragma once

#include <algorithm>
#include <cstdint>

#include "raster/span_walker.h"
#include "render/frame.h"
#include "shade/phong_method.h"

namespace fastshade::render {

struct TileRect {
  int x0, y0, x1, y1;
};

inline TileRect TileBounds(const TileContext& ctx, int tile) {
  const int tx = tile % ctx.grid.tilesX, ty = tile / ctx.grid.tilesX;
  return {tx * kTileSize, ty * kTileSize, std::min((tx + 1) * kTileSize, ctx.output.width),
          std::min((ty + 1) * kTileSize, ctx.output.height)};
}

// Places `buffer` at the tile and clears it whole (all kTileSize columns, so vectors
// running past the image's right edge read defined values) to the background (or 0 for
// coverage counting) and depth 1.0, the far plane, as glClearDepth(1) does.
inline void ClearTile(const TileContext& ctx, const TileRect& r, TileBuffer* buffer) {
  buffer->x0 = r.x0;
  buffer->y0 = r.y0;
  const uint32_t clearColor = ctx.shading->coverageCount ? 0u : ctx.shading->background;
  std::fill_n(buffer->color, kTileSize * kTileSize, clearColor);
  std::fill_n(buffer->depth, kTileSize * kTileSize, 1.0f);
}

// Writes the coverage counts of a finished tile to the output.
inline void ResolveCounts(const TileContext& ctx, const TileRect& r, TileBuffer* buffer) {
  for (int y = r.y0; y < r.y1; ++y)
    std::copy(buffer->ColorRow(y) + r.x0, buffer->ColorRow(y) + r.x1,
              ctx.output.counts + size_t(y) * ctx.output.width + r.x0);
}

// Scalar meaning of the resolve: RGBA8 words to the image's RGB bytes.
inline void ResolveRgbScalar(const TileContext& ctx, const TileRect& r, TileBuffer* buffer, int x0) {
  for (int y = r.y0; y < r.y1; ++y) {
    const uint32_t* src = buffer->ColorRow(y);
    uint8_t* dst = ctx.output.rgb + (size_t(y) * ctx.output.width + x0) * 3;
    for (int x = x0; x < r.x1; ++x, dst += 3) {
      const uint32_t c = src[x];
      dst[0] = uint8_t(c), dst[1] = uint8_t(c >> 8), dst[2] = uint8_t(c >> 16);
    }
  }
}

// shadeTriangle(tri, walk) is called for each triangle; it calls walk(spanFn) to have
// spanFn(y, x0, x1) called for the triangle's spans inside the tile.
template <class TriangleFn>
inline void ForEachTileTriangle(const TileContext& ctx, const TileRect& r, int tile,
                                TriangleFn&& shadeTriangle) {
  for (size_t c = 0; c < ctx.numChunks; ++c) {
    const BinnedChunk& chunk = ctx.chunks[c];
    const raster::TriangleSetup* tris = chunk.tris.data();
    for (uint32_t i = chunk.offsets[tile], end = chunk.offsets[tile + 1]; i < end; ++i) {
      const raster::TriangleSetup& tri = tris[chunk.ids[i]];
      shadeTriangle(tri, [&](auto&& spanFn) { raster::WalkSpans(tri, r.x0, r.y0, r.x1, r.y1, spanFn); });
    }
  }
}

// The control of an accelerated Phong method for one triangle in one tile, shared by the
// SIMD tile worker and the scalar reference: the frame's constants (context) and, per cell
// of kPhongCell x kPhongCell pixels of the tile, whether the cell's part of the triangle's
// bounding box passes the method's bound as a whole (shade::AcceptPhongPatch on the
// rectangle's corners, the planes evaluated as the span shaders evaluate them), decided on
// first use.
class PhongTileCells {
 public:
  struct Cell {
    int state = 0;  // 0: not decided yet; 1: passes; -1: fails
    int x0 = 0, x1 = 0, y0 = 0, y1 = 0;  // the rectangle, inclusive
    Vec3 intensity[4];  // hybrid: unclamped at (x0, y0), (x1, y0), (x0, y1), (x1, y1)
  };
  static constexpr int kCell = shade::kPhongCell;
  static constexpr int kCells = kTileSize / kCell;
  static constexpr int kMinCellArea = kCell * kCell / 2;

  void Begin(const FrameShading& s, const raster::TriangleSetup& tri, const TileRect& r) {
    tri_ = &tri;
    context_.method = s.phongMethod;
    context_.tolerance = s.methodTolerance;
    context_.material = &s.materials[tri.material];
    context_.bounds = &s.phongBounds[tri.material];
    context_.lights = s.lights.data();
    context_.numLights = int(s.lights.size());
    context_.specular = !(tri.flags & raster::kNoHighlight);  // adaptive shading: diffuse only
    x0_ = std::max(tri.minX, r.x0), x1_ = std::min(tri.maxX, r.x1) - 1;
    y0_ = std::max(tri.minY, r.y0), y1_ = std::min(tri.maxY, r.y1) - 1;
    tileX0_ = r.x0, tileY0_ = r.y0;
    for (Cell& c : cells_) c.state = 0;
  }
  const shade::PhongSpanContext& context() const { return context_; }
  // Whether every pixel of the triangle here is shaded exactly anyway: too narrow for a
  // span of kPhongMinSpan and for a cell of kMinCellArea (most triangles of a dense mesh).
  bool Trivial() const {
    const int w = x1_ - x0_ + 1, h = y1_ - y0_ + 1;
    return w < shade::kPhongMinSpan && w * std::min(h, kCell) < kMinCellArea;
  }

  // The linear normal at pixel (x, y).
  Vec3 NormalAt(int x, int y) const {
    const raster::Plane* p = tri_->planes;
    const int dy = y - tri_->oy, dx = x - tri_->ox;
    return {p[0].At(p[0].Row(dy), dx), p[1].At(p[1].Row(dy), dx), p[2].At(p[2].Row(dy), dx)};
  }

  // The cell of pixel (x, y) of the triangle in this tile.
  const Cell& At(int x, int y) {
    const int cx = (x - tileX0_) / kCell, cy = (y - tileY0_) / kCell;
    Cell& c = cells_[cy * kCells + cx];
    if (c.state != 0) return c;
    c.x0 = std::max(x0_, tileX0_ + cx * kCell), c.x1 = std::min(x1_, tileX0_ + cx * kCell + kCell - 1);
    c.y0 = std::max(y0_, tileY0_ + cy * kCell), c.y1 = std::min(y1_, tileY0_ + cy * kCell + kCell - 1);
    // Deciding a cell costs four exact ends and a bound (about as much as shading 100 pixels
    // exactly): not worth it for a small rectangle, whose pixels take the blocks (or, in
    // spans shorter than kPhongMinSpan, the exact shader).
    if ((c.x1 - c.x0 + 1) * (c.y1 - c.y0 + 1) < kMinCellArea) {
      c.state = -1;
      return c;
    }
    shade::PhongEnd corners[4];
    int i = 0;
    for (int py : {c.y0, c.y1})
      for (int px : {c.x0, c.x1}) corners[i++] = shade::EvalPhongEnd(context_, px, NormalAt(px, py));
    c.state = shade::AcceptPhongPatch(context_, corners) ? 1 : -1;
    for (int k = 0; k < 4; ++k) c.intensity[k] = corners[k].intensity;
    return c;
  }

  // Span [x0, x1) of row y in pieces, in order: fn(px0, px1, cell) for a piece within one
  // passing cell, fn(px0, px1, nullptr) for a run of failing cells (shaded by blocks).
  template <class Fn>
  void ForEachPiece(int y, int x0, int x1, Fn&& fn) {
    int failStart = -1;
    for (int px = x0; px < x1;) {
      const int end = std::min(x1, tileX0_ + ((px - tileX0_) / kCell + 1) * kCell);
      const Cell& c = At(px, y);
      if (c.state > 0) {
        if (failStart >= 0) fn(failStart, px, static_cast<const Cell*>(nullptr)), failStart = -1;
        fn(px, end, &c);
      } else if (failStart < 0) {
        failStart = px;
      }
      px = end;
    }
    if (failStart >= 0) fn(failStart, x1, static_cast<const Cell*>(nullptr));
  }

  // Hybrid in a passing cell: the intensity at the cell's left and right columns on row y,
  // interpolated between its corners (the bilinear form's first step), and 1/(x1 − x0).
  // Scalar meaning of a pixel: I(x) = left + (x − x0)·(right − left)·inv.
  static void HybridRow(const Cell& c, int y, Vec3* left, Vec3* right, float* inv) {
    const float ty = c.y1 > c.y0 ? float(y - c.y0) / float(c.y1 - c.y0) : 0.0f;
    *left = c.intensity[0] + (c.intensity[2] - c.intensity[0]) * ty;
    *right = c.intensity[1] + (c.intensity[3] - c.intensity[1]) * ty;
    *inv = c.x1 > c.x0 ? 1.0f / float(c.x1 - c.x0) : 0.0f;
  }

 private:
  const raster::TriangleSetup* tri_ = nullptr;
  shade::PhongSpanContext context_;
  int x0_ = 0, x1_ = -1, y0_ = 0, y1_ = -1, tileX0_ = 0, tileY0_ = 0;
  Cell cells_[kCells * kCells];
};

// Coverage counting for the watertightness tests: every covered pixel counts up by one.
inline void CountCoverageTile(const TileContext& ctx, const TileRect& r, int tile, TileBuffer* buffer) {
  ForEachTileTriangle(ctx, r, tile, [&](const raster::TriangleSetup&, auto&& walk) {
    walk([&](int y, int x0, int x1) {
      uint32_t* row = buffer->ColorRow(y);
      for (int x = x0; x < x1; ++x) ++row[x];
    });
  });
  ResolveCounts(ctx, r, buffer);
}

}  // namespace fastshade::render
