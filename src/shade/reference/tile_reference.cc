// The scalar reference of the tile worker: the same spans, shaded one pixel at a time in
// plain C++ with the formulas the SIMD kernels vectorize (and std::pow for the specular
// power). Tests compare every SIMD target against it.
#include <cmath>

#include "render/tile_loop.h"
#include "shade/lighting.h"
#include "shade/phong_method.h"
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
      // kNoHighlight (adaptive shading): the diffuse-only model, as PhongShader.
      return shade::PackColor(shade::ShadeBlinnPhong(n, s.materials[tri.material], s.lights.data(),
                                                     int(s.lights.size()), nullptr,
                                                     !(tri.flags & raster::kNoHighlight)));
    }
  }
  return 0;
}

// The accelerated Phong methods in scalar form: the same blocks (ForEachPhongBlock), each
// pixel of a block that passed its bound from the block's ends (slerp in closed form, the
// reference of the recurrence), the others exactly.
template <class ShadeFn>
void ShadePhongBlocks(const FrameShading& s, const shade::PhongSpanContext& c, const TriangleSetup& tri,
                      const float* rowValues, int x0, int x1, ShadeFn&& shadeRange) {
  auto normalAt = [&](int x) {
    const int dx = x - tri.ox;
    return Vec3{Attr(tri, rowValues, 0, dx, false), Attr(tri, rowValues, 1, dx, false), Attr(tri, rowValues, 2, dx, false)};
  };
  const shade::FrameMaterial& m = *c.material;
  auto blinnPhong = [&](Vec3 n) {
    float ndl[shade::kPhongMaxLights], ndh[shade::kPhongMaxLights];
    for (int i = 0; i < c.numLights; ++i) ndl[i] = Dot(n, c.lights[i].L), ndh[i] = Dot(n, c.lights[i].H);
    return shade::PackColor(shade::BlinnPhongFromDots(m, c.lights, c.numLights, ndl, ndh, c.specular));
  };
  shade::ForEachPhongBlock(c, x0, x1, normalAt, [&](int px0, int px1, const shade::PhongEnd* a, const shade::PhongEnd* b) {
    if (!a) return shadeRange(px0, px1, [&](int x) { return ShadePixel(s, tri, rowValues, x - tri.ox); });
    const float inv = b->x > a->x ? 1.0f / float(b->x - a->x) : 0.0f;
    float ndl[shade::kPhongMaxLights], ndh[shade::kPhongMaxLights];
    switch (c.method) {
      case shade::PhongMethod::kAdaptiveNormalize: {
        const Vec3 d = (b->n - a->n) * inv;
        return shadeRange(px0, px1, [&](int x) {
          const float t = float(x - a->x);
          return blinnPhong(Vec3{a->n.x + t * d.x, a->n.y + t * d.y, a->n.z + t * d.z});
        });
      }
      case shade::PhongMethod::kHybrid: {
        const Vec3 d = (b->intensity - a->intensity) * inv;
        return shadeRange(px0, px1, [&](int x) {
          const float t = float(x - a->x);
          const Vec3 i0 = a->intensity;
          return shade::PackColor(Vec3{i0.x + t * d.x, i0.y + t * d.y, i0.z + t * d.z});
        });
      }
      case shade::PhongMethod::kSlerp: {
        const shade::SlerpBasis basis = shade::MakeSlerpBasis(a->n, b->n, b->x - a->x);
        return shadeRange(px0, px1, [&](int x) {
          for (int i = 0; i < c.numLights; ++i)
            ndl[i] = shade::SlerpDot(basis, c.lights[i].L, x - a->x), ndh[i] = shade::SlerpDot(basis, c.lights[i].H, x - a->x);
          return shade::PackColor(shade::BlinnPhongFromDots(m, c.lights, c.numLights, ndl, ndh, c.specular));
        });
      }
      case shade::PhongMethod::kExact:
      case shade::PhongMethod::kFastRsqrt: break;
    }
    shadeRange(px0, px1, [&](int x) { return ShadePixel(s, tri, rowValues, x - tri.ox); });
  });
}

// The accelerated Phong methods in scalar form: the same cells and blocks as the SIMD
// shader (PhongTileCells, ForEachPhongBlock), each pixel of a passing cell or block from its
// corners or ends (slerp in closed form, the reference of the recurrence), the others
// exactly.
template <class ShadeFn>
void ShadePhongMethodSpan(const FrameShading& s, PhongTileCells& cells, const TriangleSetup& tri,
                          const float* rowValues, int y, int x0, int x1, ShadeFn&& shadeRange) {
  shade::PhongSpanContext c = cells.context();
  if (c.method == shade::PhongMethod::kSlerp) {
    bool all = true;
    cells.ForEachPiece(y, x0, x1, [&](int, int, const PhongTileCells::Cell* cell) { all = all && cell; });
    c.patchPasses = all;
    return ShadePhongBlocks(s, c, tri, rowValues, x0, x1, shadeRange);
  }
  cells.ForEachPiece(y, x0, x1, [&](int px0, int px1, const PhongTileCells::Cell* cell) {
    if (!cell) return ShadePhongBlocks(s, c, tri, rowValues, px0, px1, shadeRange);
    if (c.method == shade::PhongMethod::kAdaptiveNormalize) {
      const shade::FrameMaterial& m = *c.material;
      return shadeRange(px0, px1, [&](int x) {  // the linear normal, unnormalized
        const int dx = x - tri.ox;
        const Vec3 n{Attr(tri, rowValues, 0, dx, false), Attr(tri, rowValues, 1, dx, false),
                     Attr(tri, rowValues, 2, dx, false)};
        float ndl[shade::kPhongMaxLights], ndh[shade::kPhongMaxLights];
        for (int i = 0; i < c.numLights; ++i) ndl[i] = Dot(n, c.lights[i].L), ndh[i] = Dot(n, c.lights[i].H);
        return shade::PackColor(shade::BlinnPhongFromDots(m, c.lights, c.numLights, ndl, ndh, c.specular));
      });
    }
    Vec3 left, right;  // hybrid: bilinear in the cell
    float inv;
    PhongTileCells::HybridRow(*cell, y, &left, &right, &inv);
    const Vec3 d = (right - left) * inv;
    shadeRange(px0, px1, [&](int x) {
      const float t = float(x - cell->x0);
      return shade::PackColor(Vec3{left.x + t * d.x, left.y + t * d.y, left.z + t * d.z});
    });
  });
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
      s.gouraudMethod != shade::GouraudMethod::kReference && s.gouraudMethod != shade::GouraudMethod::kHighlight) {
    const uint64_t shaded = ShadeTileGouraudReference(ctx, r, tile, fb);
    ResolveRgbScalar(ctx, r, fb, r.x0);
    return shaded;
  }
  uint64_t shaded = 0;
  const bool phongMethod =
      s.model == ShadingModel::kPhong && !s.perspectiveCorrect && s.phongMethod > shade::PhongMethod::kFastRsqrt;
  PhongTileCells phongCells;
  ForEachTileTriangle(ctx, r, tile, [&](const TriangleSetup& tri, auto&& walk) {
    if (phongMethod) phongCells.Begin(s, tri, r);
    walk([&](int y, int x0, int x1) {
      const int dy = y - tri.oy;
      float rowValues[raster::kMaxPlanes];
      for (int k = 0; k < raster::kMaxPlanes; ++k) rowValues[k] = tri.planes[k].Row(dy);
      const float zRow = tri.depth.Row(dy);
      uint32_t* color = fb->ColorRow(y);
      float* depth = fb->DepthRow(y);
      auto shadeRange = [&](int px0, int px1, auto&& colorAt) {
        for (int x = px0; x < px1; ++x) {
          const float z = tri.depth.At(zRow, x - tri.ox);
          if (!(z < depth[x])) continue;  // depth test LESS: the first drawn wins a tie
          depth[x] = z;
          color[x] = colorAt(x);
          ++shaded;
        }
      };
      if (phongMethod)
        ShadePhongMethodSpan(s, phongCells, tri, rowValues, y, x0, x1, shadeRange);
      else
        shadeRange(x0, x1, [&](int x) { return ShadePixel(s, tri, rowValues, x - tri.ox); });
    });
  });
  ResolveRgbScalar(ctx, r, fb, r.x0);
  return shaded;
}

}  // namespace fastshade::render
