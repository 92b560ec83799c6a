// The tile kernel of Gouraud method "sierpinski" (METHODS.md §2), a triangle-level method
// with its own traversal (raster/sierpinski.h): one walk of the top corner sub-triangle T0, each run
// replayed onto the two other corners by translation and onto the middle one by point
// reflection, with start values replayed from T0's (shade/gouraud_fixed.h,
// SierpinskiValue), the leftover pixels and the fallback triangles shaded as `lanes` does.
// A tile worker writes only its tile; the depth test is ShadeSpan's.
#if defined(FASTSHADE_SHADE_SIERPINSKI_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef FASTSHADE_SHADE_SIERPINSKI_INL_H_
#undef FASTSHADE_SHADE_SIERPINSKI_INL_H_
#else
#define FASTSHADE_SHADE_SIERPINSKI_INL_H_
#endif

#include "raster/sierpinski.h"
#include "shade/gouraud_fixed.h"
#include "shade/gouraud_steps-inl.h"
#include "shade/tile_kernel-inl.h"

HWY_BEFORE_NAMESPACE();
namespace fastshade::shade::HWY_NAMESPACE {

template <>
struct TileKernel<Method::kSierpinski> {
  static uint64_t Shade(const FrameShading&, const raster::TileTriangles& tris, raster::TileBuffer* fb) {
    const raster::TileRect& r = tris.rect;
    GouraudStepShader<0> shader;
    uint64_t shaded = 0, triangles = 0, fallbacks = 0, replayed = 0, leftover = 0;
    tris.ForEach([&](const raster::TriangleSetup& tri, auto&& walk) {
      shader.BeginTriangle(tri);
      // Counted once: by the tile holding the triangle's first bounding-box pixel.
      const bool counts = tri.minX >= r.x0 && tri.minX < r.x1 && tri.minY >= r.y0 && tri.minY < r.y1;
      triangles += counts;
      raster::SierpinskiSplit split;
      if (!raster::MakeSierpinskiSplit(tri, &split)) {
        fallbacks += counts;
        walk([&](int y, int x0, int x1) { shaded += shader.ShadeSpan(y, x0, x1, fb->ColorRow(y), fb->DepthRow(y)); });
        return;
      }
      const FixedPlane* p = shader.planes();
      raster::ForEachSierpinskiSpan<raster::kTileSize>(
          tri, split, r.x0, r.y0, r.x1, r.y1, [&](int y, int x0, int x1, int piece, int) {
            const int xa = shader.AlignedStart(x0);
            const uint32_t start[3] = {SierpinskiValue(p[0], split, tri.ox, tri.oy, piece, xa, y),
                                       SierpinskiValue(p[1], split, tri.ox, tri.oy, piece, xa, y),
                                       SierpinskiValue(p[2], split, tri.ox, tri.oy, piece, xa, y)};
            shaded += shader.ShadeSpanFrom(start, y, x0, x1, fb->ColorRow(y), fb->DepthRow(y));
            (piece < 4 ? replayed : leftover) += uint64_t(x1 - x0);
          });
    });
    SierpinskiCounters& c = GetSierpinskiCounters();
    c.triangles.fetch_add(triangles, std::memory_order_relaxed);
    c.fallbacks.fetch_add(fallbacks, std::memory_order_relaxed);
    c.replayedPixels.fetch_add(replayed, std::memory_order_relaxed);
    c.leftoverPixels.fetch_add(leftover, std::memory_order_relaxed);
    return shaded;
  }
};

}  // namespace fastshade::shade::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // FASTSHADE_SHADE_SIERPINSKI_INL_H_
