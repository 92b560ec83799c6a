#include "geometry/clip.h"

#include <algorithm>

namespace fastshade::geometry {
namespace {

// Signed distance to plane i, >= 0 inside.
float PlaneDistance(const Vec4& c, int plane, const ClipVolume& v) {
  switch (plane) {
    case 0: return c.z + c.w;               // near:  z >= -w
    case 1: return c.w - c.z;               // far:   z <= w
    case 2: return c.x + v.guardX * c.w;    // left:  x >= -g w
    case 3: return v.guardX * c.w - c.x;    // right: x <= g w
    case 4: return c.y + v.guardY * c.w;    // bottom
    default: return v.guardY * c.w - c.y;  // top
  }
}

ClipVertex Lerp(const ClipVertex& a, const ClipVertex& b, float t, int numAttrs) {
  ClipVertex r;
  r.clip = {a.clip.x + (b.clip.x - a.clip.x) * t, a.clip.y + (b.clip.y - a.clip.y) * t,
            a.clip.z + (b.clip.z - a.clip.z) * t, a.clip.w + (b.clip.w - a.clip.w) * t};
  for (int k = 0; k < numAttrs; ++k) r.attr[k] = a.attr[k] + (b.attr[k] - a.attr[k]) * t;
  return r;
}

}  // namespace

ClipVolume MakeClipVolume(int width, int height) {
  // Pixel x = (ndc + 1) * width / 2 must stay below the range with room for rounding.
  const float limit = kGuardBandPixels * 0.9f;
  return {std::max(1.0f, 2.0f * limit / float(width) - 1.0f),
          std::max(1.0f, 2.0f * limit / float(height) - 1.0f)};
}

uint32_t OutCode(const Vec4& c, const ClipVolume& volume) {
  uint32_t code = 0;
  for (int i = 0; i < 6; ++i)
    if (!(PlaneDistance(c, i, volume) >= 0.0f)) code |= 1u << i;  // NaN counts as outside
  return code;
}

int ClipPolygon(const ClipVertex in[3], int numAttrs, uint32_t planes, const ClipVolume& volume,
                ClipVertex out[kMaxClipVerts]) {
  ClipVertex bufA[kMaxClipVerts], bufB[kMaxClipVerts];
  ClipVertex* src = bufA;
  ClipVertex* dst = bufB;
  std::copy(in, in + 3, src);
  int count = 3;
  for (int plane = 0; plane < 6 && count > 0; ++plane) {
    if (!(planes & (1u << plane))) continue;
    int n = 0;
    for (int i = 0; i < count; ++i) {
      const ClipVertex& a = src[i];
      const ClipVertex& b = src[(i + 1) % count];
      const float da = PlaneDistance(a.clip, plane, volume);
      const float db = PlaneDistance(b.clip, plane, volume);
      if (da >= 0) dst[n++] = a;
      if ((da >= 0) != (db >= 0)) {
        // Always interpolate from the inside vertex, so a shared edge is cut at the same
        // point from both of its triangles.
        dst[n++] = da >= 0 ? Lerp(a, b, da / (da - db), numAttrs) : Lerp(b, a, db / (db - da), numAttrs);
      }
    }
    std::swap(src, dst);
    count = n;
  }
  std::copy(src, src + count, out);
  return count;
}

}  // namespace fastshade::geometry
