// The SIMD tile worker: one dynamically dispatched call per tile rasterizes the tile's
// triangles into spans and shades each span on whole vectors.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/tile_worker.cc"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"
#include "fastshade/render.h"
#include "render/tile_loop.h"
#include "shade/flat-inl.h"
#include "shade/gouraud-inl.h"
#include "shade/phong-inl.h"

HWY_BEFORE_NAMESPACE();
namespace fastshade::render::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
namespace sh = shade::HWY_NAMESPACE;

// One span [x0, x1) of row y. Vectors start at the aligned x below x0 and run past x1 to a
// whole vector (the tile's padding), instead of a scalar tail; lanes outside the span are
// masked. Scalar meaning, per pixel x in [x0, x1):
//   z = depth plane; if (z < depth[x]) { depth[x] = z; color[x] = shader(x); }
template <class Shader>
HWY_INLINE uint64_t ShadeSpan(const raster::TriangleSetup& tri, const Shader& shader, int y,
                              int x0, int x1, uint32_t* HWY_RESTRICT colorRow,
                              float* HWY_RESTRICT depthRow) {
  const sh::DF df;
  const sh::DI di;
  const sh::DU du;
  const int N = int(hn::Lanes(df));
  const int dy = y - tri.oy;
  const float zRow = tri.depth.Row(dy);
  const typename Shader::Row row = shader.BeginRow(tri, dy);
  const auto lo = hn::Set(di, x0 - 1), hi = hn::Set(di, x1);
  const auto lane = hn::Iota(di, 0);
  uint64_t shaded = 0;
  for (int xa = x0 & ~(N - 1); xa < x1; xa += N) {
    const auto x = hn::Add(hn::Set(di, xa), lane);
    const auto inSpan = hn::And(hn::Gt(x, lo), hn::Lt(x, hi));
    const sh::VF dx = hn::ConvertTo(df, hn::Sub(x, hn::Set(di, tri.ox)));
    const sh::VF z = sh::EvalPlane(zRow, tri.depth.ax, dx);
    const auto visible = hn::And(hn::RebindMask(df, inSpan), hn::Lt(z, hn::Load(df, depthRow + xa)));
    if (hn::AllFalse(df, visible)) continue;
    hn::BlendedStore(z, visible, df, depthRow + xa);
    hn::BlendedStore(shader.Shade(row, dx), hn::RebindMask(du, visible), du, colorRow + xa);
    shaded += hn::CountTrue(df, visible);
  }
  return shaded;
}

template <class Shader>
uint64_t ShadeTileWith(const TileContext& ctx, const TileRect& r, int tile, Shader shader) {
  Framebuffer& fb = *ctx.framebuffer;
  uint64_t shaded = 0;
  ForEachTileTriangle(ctx, r, tile, [&](const raster::TriangleSetup& tri, auto&& walk) {
    shader.BeginTriangle(tri);
    walk([&](int y, int x0, int x1) {
      shaded += ShadeSpan(tri, shader, y, x0, x1, fb.ColorRow(y), fb.DepthRow(y));
    });
  });
  return shaded;
}

uint64_t ShadeTileKernel(const TileContext& ctx, int tile) {
  const TileRect r = TileBounds(ctx, tile);
  ClearTile(ctx, r);
  const FrameShading& s = *ctx.shading;
  if (s.coverageCount) {
    CountCoverageTile(ctx, r, tile);
    return 0;
  }
  const int numLights = int(s.lights.size());
  switch (s.model) {
    case ShadingModel::kFlat:
      return ShadeTileWith(ctx, r, tile, sh::FlatShader());
    case ShadingModel::kGouraud:
      return s.perspectiveCorrect ? ShadeTileWith(ctx, r, tile, sh::GouraudShader<true>())
                                  : ShadeTileWith(ctx, r, tile, sh::GouraudShader<false>());
    case ShadingModel::kPhong:
      return s.perspectiveCorrect
                 ? ShadeTileWith(ctx, r, tile, sh::PhongShader<true>(s.materials.data(), s.lights.data(), numLights))
                 : ShadeTileWith(ctx, r, tile, sh::PhongShader<false>(s.materials.data(), s.lights.data(), numLights));
  }
  return 0;
}

const char* TargetNameKernel() { return hwy::TargetName(HWY_TARGET); }

}  // namespace fastshade::render::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace fastshade::render {

HWY_EXPORT(ShadeTileKernel);
HWY_EXPORT(TargetNameKernel);

uint64_t ShadeTile(const TileContext& ctx, int tile) {
  return HWY_DYNAMIC_DISPATCH(ShadeTileKernel)(ctx, tile);
}

}  // namespace fastshade::render

namespace fastshade {
std::string ActiveSimdTarget() { return HWY_DYNAMIC_DISPATCH(render::TargetNameKernel)(); }
}  // namespace fastshade
#endif  // HWY_ONCE
