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
    for (uint32_t i = chunk.offsets[tile], end = chunk.offsets[tile + 1]; i < end; ++i) {
      const raster::TriangleSetup& tri = chunk.tris[chunk.ids[i]];
      shadeTriangle(tri, [&](auto&& spanFn) { raster::WalkSpans(tri, r.x0, r.y0, r.x1, r.y1, spanFn); });
    }
  }
}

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
