// What one frame hands from the triangle stage to the tile workers: the binned triangles,
// the frame's shading and where finished tiles go.
#pragma once

#include <cstddef>
#include <cstdint>

#include "raster/bin.h"
#include "raster/tile.h"
#include "shade/frame_shading.h"

namespace fastshade::render {

// One pass of a frame of several samples (anti-aliasing) or with a transparent background:
// the pass's tiles add their R, G, B and A bytes to the sums of the passes before it; the
// last pass resolves each tile to the image instead (ResolveSampledTile).
// A tile in which a pass shades no pixel is all background: it adds nothing to the sums
// but a count in blankPasses, so that the background around a small model costs no memory
// traffic per sample.
struct SamplePass {
  uint16_t* sums = nullptr;  // width*height*4, R, G, B, A summed over the passes so far (<= 16*255)
  uint8_t* blankPasses = nullptr;  // per tile: the passes before this one that shaded none of it
  int index = 0, count = 1;  // this pass, of count
  bool transparent = false;  // BackgroundMode::kTransparent: alpha to output.alpha
  bool First() const { return index == 0; }
  bool Last() const { return index == count - 1; }
  // Whether tiles go through ResolveSampledTile (sums may be null for one transparent pass).
  bool Sampled() const { return count > 1 || transparent; }
};

// Where finished tiles go: the RGB image (directly, or through the passes' sums), or
// (coverage counting, for the watertightness tests) a per-pixel count of the writes, with
// no depth test and no shading.
struct FrameOutput {
  uint8_t* rgb = nullptr;      // width*height*3 bytes, rows top to bottom
  uint8_t* alpha = nullptr;    // width*height, with a transparent background
  uint32_t* counts = nullptr;  // width*height: coverage counting instead of rgb
  SamplePass pass;             // one sample, opaque: the tiles straight to rgb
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
