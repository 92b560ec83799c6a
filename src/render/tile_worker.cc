// The tile workers: one dynamically dispatched call per tile clears the tile, runs the
// frame's method's tile kernel (a table over the registry, shade/methods.h) and resolves
// the finished tile to the image; and the same with the scalar reference kernels.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/tile_worker.cc"
#include <array>
#include <utility>

#include "fastshade/render.h"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"
#include "render/frame.h"
#include "render/tile_output.h"
#include "shade/flat-inl.h"
#include "shade/gouraud-inl.h"
#include "shade/gouraud_steps-inl.h"
#include "shade/phong-inl.h"
#include "shade/phong_methods-inl.h"
#include "shade/sierpinski-inl.h"
#include "shade/tile_kernel-inl.h"

HWY_BEFORE_NAMESPACE();
namespace fastshade::render::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
namespace sh = shade::HWY_NAMESPACE;

using TileKernelFn = uint64_t (*)(const shade::FrameShading&, const raster::TileTriangles&, raster::TileBuffer*);

// kKernels[m] is TileKernel<Method(m)>::Shade of this target, for every method of the registry.
template <size_t... I>
constexpr std::array<TileKernelFn, shade::kNumMethods> MakeTileKernels(std::index_sequence<I...>) {
  return {&sh::TileKernel<shade::Method(I)>::Shade...};
}
constexpr std::array<TileKernelFn, shade::kNumMethods> kKernels =
    MakeTileKernels(std::make_index_sequence<shade::kNumMethods>());

// The finished tile to the image: RGBA8 words to RGB bytes, whole vectors of pixels and
// the scalar form (ResolveRgbScalar) for the rest of a row at the image's right edge.
void ResolveRgb(const TileContext& ctx, const raster::TileRect& r, raster::TileBuffer* fb) {
  const hn::ScalableTag<uint8_t> d8;
  const int N = int(hn::Lanes(d8));  // pixels per step
  const int whole = r.x0 + (r.x1 - r.x0) / N * N;
  for (int y = r.y0; y < r.y1; ++y) {
    const uint8_t* src = reinterpret_cast<const uint8_t*>(fb->ColorRow(y) + r.x0);
    uint8_t* dst = ctx.output.rgb + (size_t(y) * ctx.grid.width + r.x0) * 3;
    for (int x = r.x0; x < whole; x += N, src += 4 * N, dst += 3 * N) {
      hn::Vec<decltype(d8)> cr, cg, cb, ca;
      hn::LoadInterleaved4(d8, src, cr, cg, cb, ca);
      hn::StoreInterleaved3(cr, cg, cb, d8, dst);
    }
  }
  if (whole < r.x1) ResolveRgbScalar(ctx, r, fb, whole);
}

uint64_t ShadeTileKernel(const TileContext& ctx, int tile, raster::TileBuffer* fb) {
  return RunTile(
      ctx, tile, fb,
      [&](const raster::TileTriangles& tris) { return kKernels[size_t(ctx.shading->method)](*ctx.shading, tris, fb); },
      [&](const raster::TileTriangles& tris) {
        ctx.output.pass.Sampled() ? ResolveSampledTile(ctx, tris, fb) : ResolveRgb(ctx, tris.rect, fb);
      });
}

const char* TargetNameKernel() { return hwy::TargetName(HWY_TARGET); }

}  // namespace fastshade::render::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "shade/reference/tile_reference.h"

namespace fastshade::render {

HWY_EXPORT(ShadeTileKernel);
HWY_EXPORT(TargetNameKernel);

uint64_t ShadeTile(const TileContext& ctx, int tile, raster::TileBuffer* buffer) {
  return HWY_DYNAMIC_DISPATCH(ShadeTileKernel)(ctx, tile, buffer);
}

uint64_t ShadeTileReference(const TileContext& ctx, int tile, raster::TileBuffer* buffer) {
  return RunTile(
      ctx, tile, buffer,
      [&](const raster::TileTriangles& tris) { return shade::ShadeTileReference(*ctx.shading, tris, buffer); },
      [&](const raster::TileTriangles& tris) {
        ctx.output.pass.Sampled() ? ResolveSampledTile(ctx, tris, buffer)
                                  : ResolveRgbScalar(ctx, tris.rect, buffer, tris.rect.x0);
      });
}

}  // namespace fastshade::render

namespace fastshade {
std::string ActiveSimdTarget() { return HWY_DYNAMIC_DISPATCH(render::TargetNameKernel)(); }
}  // namespace fastshade
#endif  // HWY_ONCE
