// The triangle stage of a frame: assemble triangles from the transformed vertices, clip,
// cull, set up (src/raster/setup.h) and bin them, in parallel over fixed-size chunks.
#pragma once

#include <memory>
#include <mutex>
#include <vector>

#include "render/vertex_stage.h"
#include "render/frame.h"

namespace fastshade::render {

struct ModelInput {
  const Mesh* mesh;
  // The model's vertex stage; its stream, or null when the triangle stage transforms
  // each corner itself (TransformPerCorner).
  const VertexTransform* transform;
  const VertexStream* verts;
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

// The arenas a frame's chunks are set up into: one per thread setting up a chunk at the
// same time, taken for a chunk and given back after it.
class SetupArenas {
 public:
  // Empties every arena (keeping its memory) and makes sure there are `threads` of them,
  // each with room for at least `records` (fresh room advised for huge pages).
  void BeginFrame(size_t threads, size_t records);
  SetupArena* Acquire();
  void Release(SetupArena* arena);
  size_t CapacityRecords() const;

 private:
  std::vector<std::unique_ptr<SetupArena>> arenas_;
  std::vector<SetupArena*> free_;
  std::mutex mutex_;
};

// Fills `chunks` (resized to the chunk count), their records in `arenas`. The chunks'
// and arenas' storage is reused from the previous frame, so a steady stream of frames
// allocates nothing here.
void SetupAndBinTriangles(const std::vector<ModelInput>& models, const FrameShading& shading,
                          int width, int height, bool cullBack, bool twoSided, const TileGrid& grid,
                          SetupArenas* arenas, std::vector<BinnedChunk>* chunks, SetupStats* stats);

// Sets up and bins triangles given directly in screen space (pixels, y down), 3
// vertices each: the same setup, binning and tile path as a frame, for the coverage tests.
std::vector<BinnedChunk> SetupAndBinScreenTriangles(const std::vector<raster::ScreenVertex>& verts,
                                                    int width, int height, bool cullBack,
                                                    const TileGrid& grid, SetupArenas* arenas);

}  // namespace fastshade::render
