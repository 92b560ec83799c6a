// Clipping in homogeneous clip space (OpenGL's, -w <= z <= w): against the near and far
// planes, and against a guard band in x and y far outside the viewport, so that only
// enormous triangles are cut there and the rasterizer's fixed-point range is never
// exceeded. Attributes are interpolated linearly in clip space, which is
// perspective-correct.
#pragma once

#include <cstdint>

#include "fastshade/math.h"

namespace fastshade::geometry {

inline constexpr int kMaxClipAttrs = 6;
// A triangle clipped by 6 planes has at most 3 + 6 vertices.
inline constexpr int kMaxClipVerts = 9;

struct ClipVertex {
  Vec4 clip;
  float attr[kMaxClipAttrs] = {};  // unused slots stay 0 (ToScreen copies all six)
};

// Largest screen coordinate magnitude (pixels) that clipping keeps vertices inside and
// that triangle setup accepts (raster/setup.h): snapped to 1/256 pixel, |x| <= 2^16 keeps
// every edge product far inside 64 bits.
inline constexpr float kGuardBandPixels = 65536.0f;

// Guard band in NDC units: |x| <= guardX * w and |y| <= guardY * w.
struct ClipVolume {
  float guardX, guardY;
};

// For an image of width x height pixels: the widest band whose pixels still fit the
// rasterizer's range (kGuardBandPixels, with margin).
ClipVolume MakeClipVolume(int width, int height);

// Bit i set: outside plane i (near, far, left, right, bottom, top).
uint32_t OutCode(const Vec4& c, const ClipVolume& volume);

// Sutherland-Hodgman against the planes in `planes` (a mask of out-code bits). Returns
// the vertex count of the clipped convex polygon in `out` (0 if nothing is left).
int ClipPolygon(const ClipVertex in[3], int numAttrs, uint32_t planes, const ClipVolume& volume,
                ClipVertex out[kMaxClipVerts]);

}  // namespace fastshade::geometry
