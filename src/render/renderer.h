// Internal entry points of the frame pipeline used by tests and tools.
#pragma once

#include <cstdint>
#include <vector>

#include "raster/bin.h"
#include "raster/setup.h"

namespace fastshade::render {

// How many times each pixel (row-major, width*height) is covered by the given screen-space
// triangles (3 vertices each, pixels, y down), through the frame's setup, binning and
// tile workers with `threads` threads (0: all).
std::vector<uint32_t> CoverageCounts(const std::vector<raster::ScreenVertex>& verts, int width, int height, int threads,
                                     bool cullBack = false);

// The same for triangles already set up and binned on the tile grid of a width x height
// image (the highlight method's pieces, for its watertightness tests).
std::vector<uint32_t> CoverageCounts(const std::vector<raster::BinnedChunk>& chunks, int width, int height);

}  // namespace fastshade::render
