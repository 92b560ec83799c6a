// The triangle stage of a frame: assemble triangles from the transformed vertices, clip,
// cull, set up (src/raster/setup.h) and bin them, in parallel over fixed-size chunks.
#pragma once

#include <vector>

#include "geometry/transform.h"
#include "render/frame.h"

namespace fastshade::render {

struct ModelInput {
  const Mesh* mesh;
  const geometry::VertexStream* verts;
  uint16_t material;
};

struct SetupStats {
  uint64_t trianglesIn = 0, trianglesSetup = 0;
  // Adaptive shading: triangles set up with the full model; the highlight method: input
  // triangles split and the pieces they became (render/highlight_split.h).
  uint64_t trianglesFullModel = 0, trianglesSplit = 0, highlightPieces = 0;
};

// Triangles per chunk: fixed, so binning order (and the image) never depends on threads.
inline constexpr size_t kChunkTriangles = 4096;

// Fills `chunks` (resized to the chunk count; the chunks' storage is reused from the
// previous frame, so a steady stream of frames allocates nothing here).
void SetupAndBinTriangles(const std::vector<ModelInput>& models, const FrameShading& shading,
                          int width, int height, bool cullBack, bool twoSided, const TileGrid& grid,
                          std::vector<BinnedChunk>* chunks, SetupStats* stats);

// Sets up and bins triangles given directly in screen space (pixels, y down), 3
// vertices each: the same setup, binning and tile path as a frame, for the coverage tests.
std::vector<BinnedChunk> SetupAndBinScreenTriangles(const std::vector<raster::ScreenVertex>& verts,
                                                    int width, int height, bool cullBack,
                                                    const TileGrid& grid);

}  // namespace fastshade::render
