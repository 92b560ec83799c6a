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
#include "shade/gouraud_tile-inl.h"
#include "shade/phong-inl.h"
#include "shade/phong_methods-inl.h"

HWY_BEFORE_NAMESPACE();
namespace fastshade::render::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
namespace sh = shade::HWY_NAMESPACE;

// One span [x0, x1) of row y. Vectors start at the aligned x below x0 and run past x1 to a
// whole vector (the tile's padding), instead of a scalar tail; lanes outside the span are
// masked. Scalar meaning, per pixel x in [x0, x1):
//   z = depth plane; if (z < depth[x]) { depth[x] = z; color[x] = shader(x); }
// One span [x0, x1) of row y with a per-pixel span shader, on the vector loop the Phong
// methods share (sh::ShadeSpanVectors: whole vectors from the aligned x below x0, lanes
// outside the span masked). Scalar meaning, per pixel x in [x0, x1):
//   z = depth plane; if (z < depth[x]) { depth[x] = z; color[x] = shader(x); }
template <class Shader>
HWY_INLINE uint64_t ShadeSpan(const raster::TriangleSetup& tri, const Shader& shader, int y, int x0, int x1,
                              uint32_t* HWY_RESTRICT colorRow, float* HWY_RESTRICT depthRow) {
  const int dy = y - tri.oy;
  const typename Shader::Row row = shader.BeginRow(tri, dy);
  return sh::ShadeSpanVectors(
      tri, tri.depth.Row(dy), x0, x1, colorRow, depthRow, [&](sh::VF dx) { return shader.Shade(row, dx); },
      [](int) {});
}

template <class Shader>
uint64_t ShadeTileWith(const TileContext& ctx, const TileRect& r, int tile, TileBuffer* fb, Shader shader) {
  uint64_t shaded = 0;
  ForEachTileTriangle(ctx, r, tile, [&](const raster::TriangleSetup& tri, auto&& walk) {
    shader.BeginTriangle(tri);
    walk([&](int y, int x0, int x1) {
      shaded += ShadeSpan(tri, shader, y, x0, x1, fb->ColorRow(y), fb->DepthRow(y));
    });
  });
  return shaded;
}

// The finished tile to the image: RGBA8 words to RGB bytes, whole vectors of pixels and
// the scalar form (ResolveRgbScalar) for the rest of a row at the image's right edge.
void ResolveRgb(const TileContext& ctx, const TileRect& r, TileBuffer* fb) {
  const hn::ScalableTag<uint8_t> d8;
  const int N = int(hn::Lanes(d8));  // pixels per step
  const int whole = r.x0 + (r.x1 - r.x0) / N * N;
  for (int y = r.y0; y < r.y1; ++y) {
    const uint8_t* src = reinterpret_cast<const uint8_t*>(fb->ColorRow(y) + r.x0);
    uint8_t* dst = ctx.output.rgb + (size_t(y) * ctx.output.width + r.x0) * 3;
    for (int x = r.x0; x < whole; x += N, src += 4 * N, dst += 3 * N) {
      hn::Vec<decltype(d8)> cr, cg, cb, ca;
      hn::LoadInterleaved4(d8, src, cr, cg, cb, ca);
      hn::StoreInterleaved3(cr, cg, cb, d8, dst);
    }
  }
  if (whole < r.x1) ResolveRgbScalar(ctx, r, fb, whole);
}

uint64_t ShadeTileWithModel(const TileContext& ctx, const TileRect& r, int tile, TileBuffer* fb) {
  const FrameShading& s = *ctx.shading;
  const int numLights = int(s.lights.size());
  switch (s.model) {
    case ShadingModel::kFlat:
      return ShadeTileWith(ctx, r, tile, fb, sh::FlatShader());
    case ShadingModel::kGouraud:
      if (s.perspectiveCorrect) return ShadeTileWith(ctx, r, tile, fb, sh::GouraudShader<true>());
      // The fixed-point methods step screen-linear intensity; with perspective the
      // intensity is a quotient of planes, so they apply to the affine case only.
      switch (s.gouraudMethod) {
        case shade::GouraudMethod::kReference: break;
        case shade::GouraudMethod::kHighlight: break;  // its pieces are ordinary triangles
        case shade::GouraudMethod::kIncrements: return sh::ShadeTileStepped<1>(ctx, r, tile, fb);
        case shade::GouraudMethod::kEvenOdd: return sh::ShadeTileStepped<2>(ctx, r, tile, fb);
        case shade::GouraudMethod::kLanes: return sh::ShadeTileStepped<0>(ctx, r, tile, fb);
        case shade::GouraudMethod::kSierpinski: return sh::ShadeTileSierpinski(ctx, r, tile, fb);
      }
      return ShadeTileWith(ctx, r, tile, fb, sh::GouraudShader<false>());
    case ShadingModel::kPhong:
      // The specular evaluator is a template parameter: one switch per tile, none per pixel.
      // The blocked methods interpolate along screen rows (affine): with perspective they
      // shade as `exact` (docs/PHONG.md).
      return sh::WithSpecularKind(s.specular, [&](auto spec) -> uint64_t {
        constexpr shade::SpecularKind kSpec = decltype(spec)::value;
        using M = shade::PhongMethod;
        const auto* materials = s.materials.data();
        const auto* lights = s.lights.data();
        if (s.perspectiveCorrect)
          return s.phongMethod == M::kFastRsqrt
                     ? ShadeTileWith(ctx, r, tile, fb, sh::PhongShader<true, kSpec, true>(materials, lights, numLights))
                     : ShadeTileWith(ctx, r, tile, fb, sh::PhongShader<true, kSpec>(materials, lights, numLights));
        switch (s.phongMethod) {
          case M::kExact: break;
          case M::kFastRsqrt:
            return ShadeTileWith(ctx, r, tile, fb, sh::PhongShader<false, kSpec, true>(materials, lights, numLights));
          case M::kAdaptiveNormalize: return sh::ShadeTilePhongMethod<M::kAdaptiveNormalize, kSpec>(ctx, r, tile, fb);
          case M::kSlerp: return sh::ShadeTilePhongMethod<M::kSlerp, kSpec>(ctx, r, tile, fb);
          case M::kHybrid: return sh::ShadeTilePhongMethod<M::kHybrid, kSpec>(ctx, r, tile, fb);
        }
        return ShadeTileWith(ctx, r, tile, fb, sh::PhongShader<false, kSpec>(materials, lights, numLights));
      });
  }
  return 0;
}

uint64_t ShadeTileKernel(const TileContext& ctx, int tile, TileBuffer* fb) {
  const TileRect r = TileBounds(ctx, tile);
  ClearTile(ctx, r, fb);
  if (ctx.shading->coverageCount) {
    CountCoverageTile(ctx, r, tile, fb);
    return 0;
  }
  const uint64_t shaded = ShadeTileWithModel(ctx, r, tile, fb);
  ResolveRgb(ctx, r, fb);
  return shaded;
}

const char* TargetNameKernel() { return hwy::TargetName(HWY_TARGET); }

}  // namespace fastshade::render::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace fastshade::render {

HWY_EXPORT(ShadeTileKernel);
HWY_EXPORT(TargetNameKernel);

uint64_t ShadeTile(const TileContext& ctx, int tile, TileBuffer* buffer) {
  return HWY_DYNAMIC_DISPATCH(ShadeTileKernel)(ctx, tile, buffer);
}

}  // namespace fastshade::render

namespace fastshade {
std::string ActiveSimdTarget() { return HWY_DYNAMIC_DISPATCH(render::TargetNameKernel)(); }
}  // namespace fastshade
#endif  // HWY_ONCE
