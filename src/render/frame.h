// What one frame hands from setup to the tile workers: the binned triangles, the
// per-frame shading constants, each worker's tile buffer and the output image.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "fastshade/scene.h"
#include "raster/setup.h"
#include "shade/gouraud_method.h"
#include "shade/lighting.h"
#include "shade/phong_method.h"

namespace fastshade::render {

// Square screen tiles; a tile's colour and depth rows (16 KiB each) stay in cache while a
// worker shades it. A multiple of every SIMD width, so vectors never cross tiles.
inline constexpr int kTileSize = 64;

struct FrameShading {
  ShadingModel model = ShadingModel::kPhong;
  // The method of the model (SupportedMethods), resolved: never empty. Tile workers pick
  // the span shader from (model, method).
  std::string method;
  // `method` resolved for Gouraud (once per frame; kReference for the other models).
  shade::GouraudMethod gouraudMethod = shade::GouraudMethod::kReference;
  // `method` resolved for Phong (kExact for the other models), its intensity tolerance
  // (ShadingOptions::tolerance) and each material's error-bound constants (phong_method.h).
  shade::PhongMethod phongMethod = shade::PhongMethod::kExact;
  float methodTolerance = 1.0f / 255.0f;
  std::vector<shade::PhongMaterialBounds> phongBounds;
  bool perspectiveCorrect = false;
  // Adaptive shading (ShadingOptions::adaptive): per material m and light l the cutoff
  // specularCutoff[m * lights.size() + l] of shade::AdaptiveCutoffs; empty when off.
  bool adaptive = false;
  std::vector<float> specularCutoff;
  bool coverageCount = false;  // tests: count writes per pixel, no depth test, no shading
  std::vector<shade::FrameMaterial> materials;
  // The specular evaluator every material uses (each with its own constants, spec).
  shade::SpecularKind specular = shade::SpecularKind::kExact;
  std::vector<shade::FrameLight> lights;
  uint32_t background = 0xFF000000u;
};

// A worker's tile: colour (packed RGBA8) and depth of one kTileSize x kTileSize tile,
// 32 KiB, which stays in L1/L2 while the tile is shaded; only the finished tile goes to
// memory, as the image's RGB bytes. There is no full-frame colour or depth buffer.
struct TileBuffer {
  int x0 = 0, y0 = 0;  // image position of the tile's top-left pixel
  alignas(64) uint32_t color[kTileSize * kTileSize];
  alignas(64) float depth[kTileSize * kTileSize];

  // Row y of the tile indexed by image x: ColorRow(y)[x] for x in [x0, x0 + kTileSize).
  // Span shaders use image coordinates throughout; only these two functions know the
  // tile's offset.
  uint32_t* ColorRow(int y) { return color + (y - y0) * kTileSize - x0; }
  float* DepthRow(int y) { return depth + (y - y0) * kTileSize - x0; }
};

// Where finished tiles go: the RGB image, or a per-pixel count in coverage mode.
struct FrameOutput {
  int width = 0, height = 0;
  uint8_t* rgb = nullptr;       // width*height*3 bytes, rows top to bottom
  uint32_t* counts = nullptr;   // width*height (FrameShading::coverageCount)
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
  FrameOutput output;
};

// Clears `buffer` for tile `tile`, rasterizes and shades the tile's triangles into it and
// writes the finished tile to ctx.output; returns the pixels shaded. SIMD through
// Highway's dynamic dispatch...
uint64_t ShadeTile(const TileContext& ctx, int tile, TileBuffer* buffer);
// ...and the portable scalar reference of the same work (src/shade/reference/).
uint64_t ShadeTileReference(const TileContext& ctx, int tile, TileBuffer* buffer);

// Fills chunk.offsets/ids from chunk.tris' bounding boxes.
void BinTriangles(const TileGrid& grid, BinnedChunk* chunk);

}  // namespace fastshade::render
