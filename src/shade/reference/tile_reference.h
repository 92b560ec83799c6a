// The scalar reference of the tile kernels, dispatched by the frame's method.
#pragma once

#include <cstdint>

#include "raster/bin.h"
#include "raster/tile.h"
#include "shade/frame_shading.h"

namespace fastshade::shade {

// TileKernelReference<s.method> (src/shade/reference/): shades `tris` into `fb` (placed at
// the tile and cleared); returns the pixels written.
uint64_t ShadeTileReference(const FrameShading& s, const raster::TileTriangles& tris, raster::TileBuffer* fb);

}  // namespace fastshade::shade
