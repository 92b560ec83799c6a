// The triangle stage of a frame: assemble triangles from the vertex stage's output, cull,
// resolve their corners' attributes, clip, set up (src/raster/setup.h) and bin them, in
// parallel over fixed-size chunks of the input.
#pragma once

#include <memory>
#include <mutex>
#include <vector>

#include "raster/bin.h"
#include "raster/samples.h"
#include "raster/tile.h"
#include "render/vertex_stage.h"
#include "shade/frame_shading.h"

namespace fastshade::render {

// The order in which a model's triangles' corners are taken: as stored, or reversed (a
// mirroring transform, negative determinant, turns counter-clockwise fronts clockwise;
// reversed they are counter-clockwise again, and the face normals point out).
enum class Winding : uint8_t { kAsStored, kReversed };

struct ModelInput {
  const Mesh* mesh;
  // The model's vertex stage; its stream, or null when the triangle stage transforms
  // each corner itself (TransformPerCorner).
  const VertexTransform* transform;
  const VertexStream* verts;
  uint16_t material;
  Winding winding = Winding::kAsStored;
};

struct SetupStats {
  uint64_t trianglesIn = 0, trianglesSetup = 0;
  // Adaptive shading: triangles set up with the full model; the highlight method: input
  // triangles split and the pieces they became (shade/highlight_split.h).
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
  raster::SetupArena* Acquire();
  void Release(raster::SetupArena* arena);
  size_t CapacityRecords() const;

 private:
  std::vector<std::unique_ptr<raster::SetupArena>> arenas_;
  std::vector<raster::SetupArena*> free_;
  std::mutex mutex_;
};

// What the triangle stage needs of the frame besides its models.
struct TriangleStageOptions {
  CullMode cull = CullMode::kBack;
  bool twoSided = false;
  raster::SampleOffset sample{0, 0};  // the sample this pass draws (raster/samples.h)
};

// Fills `chunks` (resized to the chunk count), their records in `arenas`. The chunks'
// and arenas' storage is reused from the previous frame, so a steady stream of frames
// allocates nothing here.
void SetupAndBinTriangles(const std::vector<ModelInput>& models, const shade::FrameShading& shading,
                          const TriangleStageOptions& options, const raster::TileGrid& grid, SetupArenas* arenas,
                          std::vector<raster::BinnedChunk>* chunks, SetupStats* stats);

// Sets up and bins triangles given directly in screen space (pixels, y down), 3
// vertices each: the same setup, binning and tile path as a frame, for the coverage tests.
std::vector<raster::BinnedChunk> SetupAndBinScreenTriangles(const std::vector<raster::ScreenVertex>& verts,
                                                            CullMode cull, const raster::TileGrid& grid,
                                                            SetupArenas* arenas);

}  // namespace fastshade::render
