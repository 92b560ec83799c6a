// Highlights that Gouraud keeps (METHODS.md §4; `--shading gouraud --method highlight`):
// the triangle-level transform the triangle stage applies before setup for the registry's
// TriangleStage::kSplitAtHighlights.
//
// A triangle whose Gouraud interpolation misses a highlight by more than
// kHighlightToleranceLevels 8-bit levels (at an edge's §4 peak, at the interior peak where
// the normal is H, or, once split, at an edge midpoint) is split there into pieces whose
// new vertices get the interpolated normal and exact lighting; the pieces are split again,
// down to split points of generation kHighlightMaxDepth and at most kHighlightMaxPieces
// pieces. Each piece is an ordinary TriangleSetup shaded by the `reference` span shader.
//
// No cracks, by construction: a piece's edges on its parent's boundary keep the parent's
// exact edge function, its inner edges are shared exactly (same snapped ends) by the two
// pieces on either side, and it keeps the parent's depth plane. So the pieces cover
// exactly the parent's pixels, each once, at the parent's depth, whatever the neighbour
// does: coverage and depth are those of classic Gouraud. The shading is continuous across
// a shared edge as well, because whether and where an edge is split is a function of its
// two end vertices alone (computed in a fixed order of the two), so both triangles that
// share it split it at the same point with the same colour. docs/HIGHLIGHTS.md has the
// details and the cases left out (clipped triangles, slivers).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "fastshade/math.h"
#include "raster/bin.h"
#include "raster/setup.h"
#include "shade/frame_shading.h"

namespace fastshade::shade {

// A split is made where the exact intensity exceeds the Gouraud interpolation by more than
// this (max over the channels), and only on edges where some light's specular term can
// reach it. Chosen by measurement (docs/HIGHLIGHTS.md): smaller values spend the pieces on
// small errors and reach the limits below sooner, which gave a larger error in the end.
inline constexpr double kHighlightToleranceLevels = 2.0;
// The deepest split point: a vertex of the input triangle has generation 0, a split point
// one more than the larger of its edge's ends (an inner point: of its triangle's vertices).
// A property of the edge, so two triangles sharing an edge stop splitting it alike. And
// the most pieces one input triangle becomes (a bound on time and memory; reaching it can
// leave a shading step, never a crack, at the edges it leaves unsplit).
inline constexpr int kHighlightMaxDepth = 6;
inline constexpr int kHighlightMaxPieces = 1024;

struct HighlightCounters {
  uint64_t split = 0;   // input triangles split
  uint64_t pieces = 0;  // pieces emitted for the split triangles
};

// Sets up the (unclipped) triangle v of the gouraud method "highlight" and appends it to
// `out`, split at its highlights when it has any. normals: the vertices' unit world normals;
// v[i].attr: the front colour (0..2) and, two-sided, the back colour (3..5), as the
// triangle stage lays them out. Returns whether the triangle was kept (not culled, visible).
bool EmitHighlightTriangle(const raster::ScreenVertex v[3], const Vec3 normals[3], int width, int height,
                           const raster::SetupOptions& options, uint16_t material, const FrameShading& shading,
                           raster::SetupList* out, HighlightCounters* counters);

// Test hook. The snapped vertices (1/256 pixel) of one piece.
using PieceVertices = std::array<std::array<int64_t, 2>, 3>;
// The pieces EmitHighlightTriangle makes of one screen triangle (attr[0..2] its colour, the
// frame's first material), and their snapped vertices.
std::vector<raster::TriangleSetup> HighlightPieces(const raster::ScreenVertex v[3], const Vec3 normals[3],
                                                   const FrameShading& shading, int width, int height,
                                                   std::vector<PieceVertices>* vertices = nullptr);

}  // namespace fastshade::shade
