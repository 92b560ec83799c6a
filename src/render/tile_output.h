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

// A sample pass's tile (its triangles `tris`, columns [r.x0, r.x1) of tris.rect): added to
// the passes' sums (integer sums, so the image cannot depend on the order of anything),
// the first pass with triangles in the tile storing them; a pass with none there only
// counts itself in blankPasses. The last pass resolves instead, from the sums, its own
// bytes and the blank passes' background:
//   opaque:      each channel the rounded mean, (sum + n/2) / n, over n samples;
//   transparent: alpha the rounded share of covered samples, (sumA + n/2) / n, and the
//                colour the rounded mean of the k covered samples alone (straight alpha;
//                background samples are 0 in every channel, a covered one adds 255 to
//                sumA), 0 where k = 0.
inline void ResolveSampledTile(const TileContext& ctx, const raster::TileTriangles& tris, raster::TileBuffer* buffer) {
  const SamplePass& pass = ctx.output.pass;
  const raster::TileRect& r = tris.rect;
  const int blankBefore = pass.blankPasses ? pass.blankPasses[tris.tile] : 0;
  const bool summed = pass.index > blankBefore;  // an earlier pass stored sums for the tile
  if (!pass.Last() && tris.Empty()) {
    ++pass.blankPasses[tris.tile];
    return;
  }
  const int width = ctx.grid.width;
  const uint32_t clear = ctx.ClearColor();
  uint32_t background[4];
  for (int c = 0; c < 4; ++c) background[c] = (clear >> (8 * c)) & 0xFF;
  for (int y = r.y0; y < r.y1; ++y) {
    const uint8_t* src = reinterpret_cast<const uint8_t*>(buffer->ColorRow(y) + r.x0);
    uint16_t* sums = pass.sums + (size_t(y) * width + r.x0) * 4;
    const int values = (r.x1 - r.x0) * 4;
    if (!pass.Last()) {
      if (!summed) {
        for (int i = 0; i < values; ++i) sums[i] = src[i];
      } else {
        for (int i = 0; i < values; ++i) sums[i] = uint16_t(sums[i] + src[i]);
      }
      continue;
    }
    const size_t row = size_t(y) * width;
    for (int x = r.x0, i = 0; x < r.x1; ++x, i += 4) {
      uint32_t total[4];
      for (int c = 0; c < 4; ++c) total[c] = (summed ? sums[i + c] : 0u) + src[i + c] + uint32_t(blankBefore) * background[c];
      uint32_t divisor = uint32_t(pass.count);
      if (pass.transparent) {
        ctx.output.alpha[row + x] = uint8_t((total[3] + divisor / 2) / divisor);
        divisor = total[3] / 255;
      }
      uint8_t* rgb = ctx.output.rgb + (row + x) * 3;
      for (int c = 0; c < 3; ++c) rgb[c] = divisor ? uint8_t((total[c] + divisor / 2) / divisor) : 0;
    }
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
// shade(tris) (the pixels shaded) and resolve(tris) to the image.
template <class ShadeFn, class ResolveFn>
uint64_t RunTile(const TileContext& ctx, int tile, raster::TileBuffer* buffer, ShadeFn&& shade, ResolveFn&& resolve) {
  const raster::TileTriangles tris = ctx.Triangles(tile);
  buffer->Clear(tris.rect, ctx.ClearColor());
  if (ctx.output.counts) {
    CountCoverageTile(ctx, tris, buffer);
    return 0;
  }
  const uint64_t shaded = shade(tris);
  resolve(tris);
  return shaded;
}

}  // namespace fastshade::render
