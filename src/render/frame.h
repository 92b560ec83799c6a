// What one frame hands from setup to the tile workers: the binned triangles, the
// per-frame shading constants and the framebuffer the tiles own.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "fastshade/scene.h"
#include "hwy/aligned_allocator.h"
#include "raster/setup.h"
#include "shade/lighting.h"

namespace fastshade::render {

// Square screen tiles; a tile's colour and depth rows (16 KiB each) stay in cache while a
// worker shades it. A multiple of every SIMD width, so vectors never cross tiles.
inline constexpr int kTileSize = 64;

struct FrameShading {
  ShadingModel model = ShadingModel::kPhong;
  // The method of the model (SupportedMethods), resolved: never empty. Tile workers pick
  // the span shader from (model, method).
  std::string method;
  bool perspectiveCorrect = false;
  bool coverageCount = false;  // tests: count writes per pixel, no depth test, no shading
  std::vector<shade::FrameMaterial> materials;
  std::vector<shade::FrameLight> lights;
  uint32_t background = 0xFF000000u;
};

// Colour (packed RGBA8) and depth, rows padded to whole tiles.
struct Framebuffer {
  int width = 0, height = 0, stride = 0;  // stride in pixels, a multiple of kTileSize
  hwy::AlignedFreeUniquePtr<uint32_t[]> color;
  hwy::AlignedFreeUniquePtr<float[]> depth;

  Framebuffer(int w, int h);
  uint32_t* ColorRow(int y) { return color.get() + size_t(y) * stride; }
  float* DepthRow(int y) { return depth.get() + size_t(y) * stride; }
};

// Triangles of one fixed-size chunk of the input, in input order, with their tile bins
// as a compressed list: ids[offsets[t] .. offsets[t+1]) index tris for tile t. Chunks are
// a fixed number of input triangles, independent of the thread count, and a tile reads
// the chunks in order, so every pixel sees the triangles in submission order.
struct BinnedChunk {
  std::vector<raster::TriangleSetup> tris;
  std::vector<uint32_t> offsets;
  std::vector<uint32_t> ids;
};

struct TileGrid {
  int tilesX = 0, tilesY = 0;
  int Count() const { return tilesX * tilesY; }
};

struct TileContext {
  const FrameShading* shading;
  const BinnedChunk* chunks;
  size_t numChunks;
  TileGrid grid;
  Framebuffer* framebuffer;
};

// Clears tile `tile`, rasterizes and shades its triangles; returns the pixels shaded.
// SIMD through Highway's dynamic dispatch...
uint64_t ShadeTile(const TileContext& ctx, int tile);
// ...and the portable scalar reference of the same work (src/shade/reference/).
uint64_t ShadeTileReference(const TileContext& ctx, int tile);

// Fills chunk.offsets/ids from chunk.tris' bounding boxes.
void BinTriangles(const TileGrid& grid, BinnedChunk* chunk);

}  // namespace fastshade::render
