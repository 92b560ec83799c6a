// Adaptive shading (METHODS.md §9, `--adaptive`): per set-up triangle, whether any light's
// specular term can reach half an 8-bit level on it; where none can, the triangle is
// flagged raster::kNoHighlight and the span shaders take the diffuse-only model.
#pragma once

#include <cstddef>
#include <cstdint>

#include "fastshade/math.h"
#include "raster/bin.h"
#include "shade/frame_shading.h"

namespace fastshade::shade {

// What adaptive shading knows of one input triangle, by shading model.
struct AdaptiveTriangle {
  Vec3 normal[3]{};              // phong: the vertices' unit world normals
  uint8_t vertexFull[3]{};       // gouraud: render::VertexStream::fullModel of the vertices
  bool faceFull[2]{true, true};  // flat: the front and the back colour kept a specular term
};

// How MarkAdaptive counts the pieces of one input triangle it keeps the full model for.
enum class AdaptiveCount : uint8_t {
  kEachPiece,      // every piece (a clipped triangle's fan)
  kInputTriangle,  // at most one: the pieces of the highlight method count as their input triangle
};

// Flags tris[first, end) — the pieces of one input triangle — raster::kNoHighlight when no
// light's specular term can reach half a level on them (phong: TriangleMayHaveHighlight on
// the vertex normals, flipped for a two-sided back face; gouraud and flat: no vertex or
// face colour kept one). Returns how many it kept the full model for, counted as `count`.
uint64_t MarkAdaptive(const FrameShading& shading, const AdaptiveTriangle& t, uint16_t material, bool twoSided,
                      raster::SetupList* tris, size_t first, AdaptiveCount count);

}  // namespace fastshade::shade
