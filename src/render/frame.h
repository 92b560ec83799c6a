// What one frame hands from the triangle stage to the tile workers: the binned triangles,
// the frame's shading and where finished tiles go.
#pragma once

#include <cstddef>
#include <cstdint>

#include "raster/bin.h"
#include "raster/tile.h"
#include "shade/frame_shading.h"

namespace fastshade::render {

// Where finished tiles go: the RGB image; or the sums of the samples drawn so far
// (anti-aliasing, a transparent background), to which each pass adds its R, G, B and A;
// or (coverage counting, for the watertightness tests) a per-pixel count of the writes,
// with no depth test and no shading. Exactly one is set.
struct FrameOutput {
  uint8_t* rgb = nullptr;      // width*height*3 bytes, rows top to bottom
  uint16_t* sums = nullptr;    // width*height*4: R, G, B, A summed over the samples (<= 16*255)
  uint32_t* counts = nullptr;  // width*height
};

struct TileContext {
  const shade::FrameShading* shading;  // unused when counting coverage
  const raster::BinnedChunk* chunks;
  size_t numChunks;
  raster::TileGrid grid;  // also the image's size
  FrameOutput output;

  raster::TileTriangles Triangles(int tile) const { return {chunks, numChunks, tile, grid.Bounds(tile)}; }
  // The colour a tile is cleared to: the background, or 0 writes when counting.
  uint32_t ClearColor() const { return output.counts ? 0u : shading->background; }
};

// Clears `buffer` for tile `tile`, rasterizes and shades the tile's triangles into it with
// the frame's method (its TileKernel) and writes the finished tile to ctx.output; returns
// the pixels shaded. SIMD through Highway's dynamic dispatch...
uint64_t ShadeTile(const TileContext& ctx, int tile, raster::TileBuffer* buffer);
// ...and the portable scalar reference of the same work (TileKernelReference).
uint64_t ShadeTileReference(const TileContext& ctx, int tile, raster::TileBuffer* buffer);

}  // namespace fastshade::render
