// Triangle setup: fixed-point edge functions (top-left rule) and the attribute planes of
// METHODS.md §1, computed once per triangle from its snapped screen vertices.
#pragma once

#include <cmath>
#include <cstdint>

#include "geometry/clip.h"
#include "raster/edge.h"

namespace fastshade::raster {

// Up to four attribute planes; their meaning depends on the shading model:
//   gouraud: r, g, b intensity (and 1/w when perspective-correct, r,g,b then divided by w);
//   phong:   world normal x, y, z (and 1/w likewise).
inline constexpr int kMaxPlanes = 4;

struct TriangleSetup {
  EdgeSetup edges;
  int32_t minX, minY, maxX, maxY;  // pixel bounding box, half-open, clamped to the image
  int32_t ox, oy;                  // origin pixel of the planes
  Plane depth;                     // window depth in [0, 1]
  Plane planes[kMaxPlanes];
  uint32_t flatColor;  // packed RGBA8: flat shading's colour; with kTriangleColor, Phong's diffuse colour
  uint16_t material;   // index into the frame's materials
  uint16_t flags;      // kBackFacing, kNoHighlight
};

inline constexpr uint16_t kBackFacing = 1;
// Adaptive shading (METHODS.md §9, shade/highlight.h): no light's specular term can reach
// half an 8-bit level anywhere on this triangle, so the span shaders take the diffuse-only
// model (one branch per triangle). Set by the triangle stage with ShadingOptions::adaptive.
inline constexpr uint16_t kNoHighlight = 2;
// Phong on a mesh with vertex colours (Mesh::colors): flatColor holds the triangle's mean
// vertex colour, the diffuse and ambient coefficient in place of its material's
// (shade::TriangleMaterial).
inline constexpr uint16_t kTriangleColor = 4;

// One projected vertex ready for setup: screen position in pixels (x right, y down),
// window depth, 1/w, and the attribute values to interpolate.
struct ScreenVertex {
  float x, y, z, invW;
  float attr[6];
};

struct SetupOptions {
  int numPlanes = 0;             // attributes to interpolate (at most 3 with perspective)
  bool perspectiveCorrect = false;
  bool cullBack = false;
  // Two-sided lighting: for a back-facing triangle take attributes from attr[backOffset+k]
  // (gouraud's back colours), or negate them (phong's normals), instead of attr[k].
  int backOffset = -1;
  bool negateBack = false;
};

// Result of SetupTriangle. kOffscreen: no pixel centre in its box inside the image;
// kNoPixels: a small triangle (box of at most 2x2 centres) that covers none of them.
enum class SetupResult { kOk, kCulled, kDegenerate, kOffscreen, kNoPixels };

// Largest screen coordinate magnitude setup accepts; clipping keeps vertices inside it.
using geometry::kGuardBandPixels;

// A vertex's position snapped to the fixed-point grid (kSubpixelBits fraction bits), as
// SetupTriangle snaps it.
inline int64_t SnapToSubpixel(float v) { return std::lrint(double(v) * kSubpixel); }

// Whether x and y are within what setup accepts (twice the guard band: clipping keeps
// vertices inside it, float overflow while clipping may not).
inline bool InSetupRange(const ScreenVertex& v) {
  return std::abs(v.x) <= 2 * kGuardBandPixels && std::abs(v.y) <= 2 * kGuardBandPixels;
}

// Snaps the three positions (X, Y) and returns twice the signed area in screen space (y
// down): counter-clockwise in OpenGL's y-up window space, the front face, is negative.
inline int64_t SnappedArea2(const ScreenVertex v[3], int64_t X[3], int64_t Y[3]) {
  for (int i = 0; i < 3; ++i) X[i] = SnapToSubpixel(v[i].x), Y[i] = SnapToSubpixel(v[i].y);
  return DoubleArea(X[0], Y[0], X[1], Y[1], X[2], Y[2]);
}

// What SetupTriangle's first tests decide from the positions alone: the triangle is
// dropped as degenerate or, with cullBack, culled as back-facing. Lets the triangle stage
// skip a culled triangle's normals, lighting and attributes (the same range test and the
// same snapped area as SetupTriangle, so the same triangles).
inline bool SetupDropsByArea(const ScreenVertex v[3], bool cullBack) {
  if (!(InSetupRange(v[0]) && InSetupRange(v[1]) && InSetupRange(v[2]))) return false;
  int64_t X[3], Y[3];
  const int64_t area2 = SnappedArea2(v, X, Y);
  return area2 == 0 || (cullBack && area2 > 0);
}

// Snaps the vertices, culls, orients the edges, computes the bounding box inside
// [0, width) x [0, height) and the attribute planes (with perspectiveCorrect the
// attributes are interpolated as attr/w and plane numPlanes holds 1/w). Vertices must lie
// within the guard band (|x|, |y| <= kGuardBandPixels), which clipping guarantees.
// Fills everything of `out` but flatColor and material.
SetupResult SetupTriangle(const ScreenVertex v[3], int width, int height,
                          const SetupOptions& options, TriangleSetup* out);


}  // namespace fastshade::raster
