// The end of a tile's work, shared by the SIMD tile worker and the scalar reference: the
// finished tile to the image (or, counting coverage, the counts to the output).
#pragma once

#include <algorithm>
#include <cstdint>

#include "render/frame.h"

namespace fastshade::render {

// Scalar meaning of the resolve: RGBA8 words to the image's RGB bytes, columns [x0, r.x1).
inline void ResolveRgbScalar(const TileContext& ctx, const raster::TileRect& r, raster::TileBuffer* buffer, int x0) {
  const int width = ctx.grid.width;
  for (int y = r.y0; y < r.y1; ++y) {
    const uint32_t* src = buffer->ColorRow(y);
    uint8_t* dst = ctx.output.rgb + (size_t(y) * width + x0) * 3;
    for (int x = x0; x < r.x1; ++x, dst += 3) {
      const uint32_t c = src[x];
      dst[0] = uint8_t(c), dst[1] = uint8_t(c >> 8), dst[2] = uint8_t(c >> 16);
    }
  }
}

// A sample pass's tile added to the sums of the samples before it (integer sums, so the
// order of the passes cannot change the image), columns [r.x0, r.x1).
inline void AccumulateTile(const TileContext& ctx, const raster::TileRect& r, raster::TileBuffer* buffer) {
  const int width = ctx.grid.width;
  for (int y = r.y0; y < r.y1; ++y) {
    const uint8_t* src = reinterpret_cast<const uint8_t*>(buffer->ColorRow(y) + r.x0);
    uint16_t* dst = ctx.output.sums + (size_t(y) * width + r.x0) * 4;
    for (int i = 0; i < (r.x1 - r.x0) * 4; ++i) dst[i] = uint16_t(dst[i] + src[i]);
  }
}

// Coverage counting: every covered pixel of the tile's triangles counts up by one, and the
// counts go to the output.
inline void CountCoverageTile(const TileContext& ctx, const raster::TileTriangles& tris, raster::TileBuffer* buffer) {
  tris.ForEach([&](const raster::TriangleSetup&, auto&& walk) {
    walk([&](int y, int x0, int x1) {
      uint32_t* row = buffer->ColorRow(y);
      for (int x = x0; x < x1; ++x) ++row[x];
    });
  });
  const raster::TileRect& r = tris.rect;
  for (int y = r.y0; y < r.y1; ++y)
    std::copy(buffer->ColorRow(y) + r.x0, buffer->ColorRow(y) + r.x1,
              ctx.output.counts + size_t(y) * ctx.grid.width + r.x0);
}

// One tile's work around its kernel, the same for the SIMD tile worker and the scalar
// reference: the buffer placed at the tile and cleared, then either the coverage counted or
// shade(tris) (the pixels shaded) and resolve(rect) to the image.
template <class ShadeFn, class ResolveFn>
uint64_t RunTile(const TileContext& ctx, int tile, raster::TileBuffer* buffer, ShadeFn&& shade, ResolveFn&& resolve) {
  const raster::TileTriangles tris = ctx.Triangles(tile);
  buffer->Clear(tris.rect, ctx.ClearColor());
  if (ctx.output.counts) {
    CountCoverageTile(ctx, tris, buffer);
    return 0;
  }
  const uint64_t shaded = shade(tris);
  resolve(tris.rect);
  return shaded;
}

}  // namespace fastshade::render
