// Screen tiles: the unit of work of the tile workers and of binning. A tile's colour and
// depth rows stay in a worker's cache while its triangles are rasterized and shaded.
#pragma once

#include <algorithm>
#include <cstdint>

namespace fastshade::raster {

// Square tiles of 64 pixels: 16 KiB of colour and 16 KiB of depth, and a multiple of every
// SIMD width, so vectors never cross tiles.
inline constexpr int kTileSize = 64;

// A rectangle of pixels [x0, x1) x [y0, y1).
struct TileRect {
  int x0, y0, x1, y1;
};

// The tiles covering a width x height image, row by row.
struct TileGrid {
  int width = 0, height = 0;  // pixels
  int tilesX = 0, tilesY = 0;

  static TileGrid ForImage(int width, int height) {
    return {width, height, (width + kTileSize - 1) / kTileSize, (height + kTileSize - 1) / kTileSize};
  }
  int Count() const { return tilesX * tilesY; }
  // Tile t's pixels, clipped to the image at its right and bottom edges.
  TileRect Bounds(int tile) const {
    const int tx = tile % tilesX, ty = tile / tilesX;
    return {tx * kTileSize, ty * kTileSize, std::min((tx + 1) * kTileSize, width),
            std::min((ty + 1) * kTileSize, height)};
  }
  // The tiles a pixel box [x0, x1) x [y0, y1) (non-empty) touches: [*tx0, *tx1] x [*ty0, *ty1].
  static void TilesOf(int x0, int y0, int x1, int y1, int* tx0, int* ty0, int* tx1, int* ty1) {
    *tx0 = x0 / kTileSize, *tx1 = (x1 - 1) / kTileSize;
    *ty0 = y0 / kTileSize, *ty1 = (y1 - 1) / kTileSize;
  }
};

// A worker's tile: colour (packed RGBA8) and depth of one kTileSize x kTileSize tile,
// 32 KiB, which stays in L1/L2 while the tile is shaded; only the finished tile goes to
// memory. There is no full-frame colour or depth buffer.
struct TileBuffer {
  int x0 = 0, y0 = 0;  // image position of the tile's top-left pixel
  alignas(64) uint32_t color[kTileSize * kTileSize];
  alignas(64) float depth[kTileSize * kTileSize];

  // Row y of the tile indexed by image x: ColorRow(y)[x] for x in [x0, x0 + kTileSize).
  // Span shaders use image coordinates throughout; only these two functions know the
  // tile's offset.
  uint32_t* ColorRow(int y) { return color + (y - y0) * kTileSize - x0; }
  float* DepthRow(int y) { return depth + (y - y0) * kTileSize - x0; }

  // Places the buffer at tile r and clears it whole (all kTileSize columns, so vectors
  // running past the image's right edge read defined values) to `clearColor` and depth
  // 1.0, the far plane, as glClearDepth(1) does.
  void Clear(const TileRect& r, uint32_t clearColor) {
    x0 = r.x0;
    y0 = r.y0;
    std::fill_n(color, kTileSize * kTileSize, clearColor);
    std::fill_n(depth, kTileSize * kTileSize, 1.0f);
  }
};

}  // namespace fastshade::raster
