// The scalar reference of the tile worker: the same spans, shaded one pixel at a time in
// plain C++ with the formulas the SIMD kernels vectorize (and std::pow for the specular
// power). Tests compare every SIMD target against it.
#include <cmath>

#include "render/tile_loop.h"
#include "shade/lighting.h"
#include "shade/reference/gouraud_reference.h"

namespace fastshade::render {
namespace {

using raster::TriangleSetup;

// Interpolated attribute k at pixel dx of a row whose plane values are rowValues.
float Attr(const TriangleSetup& tri, const float* rowValues, int k, int dx, bool perspective) {
  const float v = tri.planes[k].At(rowValues[k], dx);
  return perspective ? v / tri.planes[3].At(rowValues[3], dx) : v;
}

uint32_t ShadePixel(const FrameShading& s, const TriangleSetup& tri, const float* rowValues,
                    int dx) {
  const bool persp = s.perspectiveCorrect;
  switch (s.model) {
    case ShadingModel::kFlat:
      return tri.flatColor;
    case ShadingModel::kGouraud:
      return shade::PackColor(shade::ToByte(Attr(tri, rowValues, 0, dx, persp)),
                              shade::ToByte(Attr(tri, rowValues, 1, dx, persp)),
                              shade::ToByte(Attr(tri, rowValues, 2, dx, persp)));
    case ShadingModel::kPhong: {
      const Vec3 n = Normalize(Vec3{Attr(tri, rowValues, 0, dx, persp), Attr(tri, rowValues, 1, dx, persp),
                                    Attr(tri, rowValues, 2, dx, persp)});
      return shade::PackColor(shade::ShadeBlinnPhong(n, s.materials[tri.material], s.lights.data(),
                                                     int(s.lights.size())));
    }
  }
  return 0;
}

}  // namespace

uint64_t ShadeTileReference(const TileContext& ctx, int tile, TileBuffer* fb) {
  const TileRect r = TileBounds(ctx, tile);
  ClearTile(ctx, r, fb);
  const FrameShading& s = *ctx.shading;
  if (s.coverageCount) {
    CountCoverageTile(ctx, r, tile, fb);
    return 0;
  }
  if (s.model == ShadingModel::kGouraud && !s.perspectiveCorrect &&
      s.gouraudMethod != shade::GouraudMethod::kReference) {
    const uint64_t shaded = ShadeTileGouraudReference(ctx, r, tile, fb);
    ResolveRgbScalar(ctx, r, fb, r.x0);
    return shaded;
  }
  uint64_t shaded = 0;
  ForEachTileTriangle(ctx, r, tile, [&](const TriangleSetup& tri, auto&& walk) {
    walk([&](int y, int x0, int x1) {
      const int dy = y - tri.oy;
      float rowValues[raster::kMaxPlanes];
      for (int k = 0; k < raster::kMaxPlanes; ++k) rowValues[k] = tri.planes[k].Row(dy);
      const float zRow = tri.depth.Row(dy);
      uint32_t* color = fb->ColorRow(y);
      float* depth = fb->DepthRow(y);
      for (int x = x0; x < x1; ++x) {
        const int dx = x - tri.ox;
        const float z = tri.depth.At(zRow, dx);
        if (!(z < depth[x])) continue;  // depth test LESS: the first drawn wins a tie
        depth[x] = z;
        color[x] = ShadePixel(s, tri, rowValues, dx);
        ++shaded;
      }
    });
  });
  ResolveRgbScalar(ctx, r, fb, r.x0);
  return shaded;
}

}  // namespace fastshade::render
