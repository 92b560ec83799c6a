// The work of one tile, shared by the SIMD tile worker and the scalar reference: clear,
// then every binned triangle in submission order, row by row, span by span.
#pragma once

#include <algorithm>
#include <cstdint>

#include "raster/span_walker.h"
#include "render/frame.h"

namespace fastshade::render {

struct TileRect {
  int x0, y0, x1, y1;
};

inline TileRect TileBounds(const TileContext& ctx, int tile) {
  const int tx = tile % ctx.grid.tilesX, ty = tile / ctx.grid.tilesX;
  const Framebuffer& fb = *ctx.framebuffer;
  return {tx * kTileSize, ty * kTileSize, std::min((tx + 1) * kTileSize, fb.width),
          std::min((ty + 1) * kTileSize, fb.height)};
}

// Clears the whole padded tile (kTileSize columns, so vectors in the padding read
// defined values) to the background (or 0 for coverage counting) and depth 1.0, the
// far plane, as glClearDepth(1) does.
inline void ClearTile(const TileContext& ctx, const TileRect& r) {
  Framebuffer& fb = *ctx.framebuffer;
  const uint32_t clearColor = ctx.shading->coverageCount ? 0u : ctx.shading->background;
  for (int y = r.y0; y < r.y1; ++y) {
    std::fill_n(fb.ColorRow(y) + r.x0, kTileSize, clearColor);
    std::fill_n(fb.DepthRow(y) + r.x0, kTileSize, 1.0f);
  }
}

// shadeTriangle(tri, walk) is called for each triangle; it calls walk(spanFn) to have
// spanFn(y, x0, x1) called for the triangle's spans inside the tile.
template <class TriangleFn>
inline void ForEachTileTriangle(const TileContext& ctx, const TileRect& r, int tile,
                                TriangleFn&& shadeTriangle) {
  for (size_t c = 0; c < ctx.numChunks; ++c) {
    const BinnedChunk& chunk = ctx.chunks[c];
    for (uint32_t i = chunk.offsets[tile], end = chunk.offsets[tile + 1]; i < end; ++i) {
      const raster::TriangleSetup& tri = chunk.tris[chunk.ids[i]];
      shadeTriangle(tri, [&](auto&& spanFn) { raster::WalkSpans(tri, r.x0, r.y0, r.x1, r.y1, spanFn); });
    }
  }
}

// Coverage counting for the watertightness tests: every covered pixel counts up by one.
inline void CountCoverageTile(const TileContext& ctx, const TileRect& r, int tile) {
  Framebuffer& fb = *ctx.framebuffer;
  ForEachTileTriangle(ctx, r, tile, [&](const raster::TriangleSetup&, auto&& walk) {
    walk([&](int y, int x0, int x1) {
      uint32_t* row = fb.ColorRow(y);
      for (int x = x0; x < x1; ++x) ++row[x];
    });
  });
}

}  // namespace fastshade::render
