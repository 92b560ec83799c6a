// What one frame hands from setup to the tile workers: the binned triangles, the
// per-frame shading constants, each worker's tile buffer and the output image.
#pragma once

#include <cstdint>
#include <memory>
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

// The setup records of the chunks one thread set up in a frame, back to back. Why not a
// vector per chunk: a chunk's vector was reserved for all its input triangles (688 KiB)
// and filled to a fraction, so its memory came from malloc in blocks too small for huge
// pages, and for a 1M-triangle model the first touch of those 4 KiB pages was most of a
// one-shot frame (47 MB of records: ~80 ms on 2 threads, against ~4 ms on 2 MiB pages).
// An arena is one dense array, big enough for huge pages, reused from frame to frame.
struct SetupArena {
  std::vector<raster::TriangleSetup> records;
};

// A chunk's triangles: a run of one arena's records. While its chunk is set up the run
// is the arena's last, so push_back appends to both; once setup is done the arenas no
// longer grow and the run stays put. A list used on its own (never Start()ed: tests,
// the highlight coverage counts) keeps an arena of its own.
class SetupList {
 public:
  // Begins an empty run at the end of `arena`.
  void Start(SetupArena* arena) {
    owned_.reset();
    arena_ = arena;
    first_ = arena->records.size();
    size_ = 0;
  }
  void push_back(const raster::TriangleSetup& tri) {
    if (arena_ == nullptr) Own();
    arena_->records.push_back(tri);  // the run is the arena's last (see Start)
    ++size_;
  }
  // Replaces the list with a copy of `tris`, in an arena of its own.
  void Assign(const std::vector<raster::TriangleSetup>& tris) {
    Own();
    owned_->records = tris;
    size_ = tris.size();
  }
  size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  raster::TriangleSetup* data() { return arena_ ? arena_->records.data() + first_ : nullptr; }
  const raster::TriangleSetup* data() const { return arena_ ? arena_->records.data() + first_ : nullptr; }
  raster::TriangleSetup& operator[](size_t i) { return data()[i]; }
  const raster::TriangleSetup& operator[](size_t i) const { return data()[i]; }
  const raster::TriangleSetup* begin() const { return data(); }
  const raster::TriangleSetup* end() const { return data() + size_; }

 private:
  void Own() {
    owned_ = std::make_unique<SetupArena>();
    arena_ = owned_.get();
    first_ = size_ = 0;
  }
  SetupArena* arena_ = nullptr;
  size_t first_ = 0, size_ = 0;
  std::unique_ptr<SetupArena> owned_;
};

// Triangles of one fixed-size chunk of the input, in input order, with their tile bins
// as a compressed list: ids[offsets[t] .. offsets[t+1]) index tris for tile t. Chunks are
// a fixed number of input triangles, independent of the thread count, and a tile reads
// the chunks in order, so every pixel sees the triangles in submission order. Which
// arena holds a chunk's records changes nothing but where they lie in memory.
struct BinnedChunk {
  SetupList tris;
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
