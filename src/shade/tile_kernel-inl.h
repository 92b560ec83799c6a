// The SIMD tile kernels' common shape: TileKernel<M> shades the triangles binned to one
// tile with method M of the registry (shade/methods.h); each method's -inl.h file
// specializes it. Most methods are a span shader run over every span of every triangle
// (ShadeTileSpans); a per-pixel shader becomes a span shader through PerPixel.
//
// A span shader has
//   void BeginTriangle(const raster::TriangleSetup&, const raster::TileRect&);
//   uint64_t ShadeSpan(int y, int x0, int x1, uint32_t* colorRow, float* depthRow);
// (the pixels written, depth-tested); a per-pixel shader has
//   void BeginTriangle(const raster::TriangleSetup&);
//   Row BeginRow(const raster::TriangleSetup&, int dy) const;
//   VU Shade(const Row&, VF dx) const;     (the colours of the vector at dx = x − tri.ox)
#if defined(FASTSHADE_SHADE_TILE_KERNEL_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef FASTSHADE_SHADE_TILE_KERNEL_INL_H_
#undef FASTSHADE_SHADE_TILE_KERNEL_INL_H_
#else
#define FASTSHADE_SHADE_TILE_KERNEL_INL_H_
#endif

#include <cstdint>
#include <utility>

#include "raster/bin.h"
#include "raster/tile.h"
#include "shade/frame_shading.h"
#include "shade/methods.h"
#include "shade/span_common-inl.h"

HWY_BEFORE_NAMESPACE();
namespace fastshade::shade::HWY_NAMESPACE {

// Method M's tile kernel: shades `tris` into `fb` (placed at the tile and cleared) and
// returns the pixels written. The primary template is never used: a method of the
// registry without a specialization fails to compile where the dispatch table is built.
template <Method M>
struct TileKernel {
  static_assert(M != M, "this method of shade/methods.h has no SIMD tile kernel (TileKernel<M>)");
};

// A per-pixel shader as a span shader: the span's vectors through ShadeSpanVectors.
template <class PixelShader>
class PerPixel {
 public:
  template <class... Args>
  explicit PerPixel(Args&&... args) : shader_(std::forward<Args>(args)...) {}
  void BeginTriangle(const raster::TriangleSetup& tri, const raster::TileRect&) {
    tri_ = &tri;
    shader_.BeginTriangle(tri);
  }
  uint64_t ShadeSpan(int y, int x0, int x1, uint32_t* HWY_RESTRICT colorRow, float* HWY_RESTRICT depthRow) {
    const raster::TriangleSetup& tri = *tri_;
    const int dy = y - tri.oy;
    const typename PixelShader::Row row = shader_.BeginRow(tri, dy);
    return ShadeSpanVectors(
        tri, tri.depth.Row(dy), x0, x1, colorRow, depthRow, [&](VF dx) { return shader_.Shade(row, dx); }, [](int) {});
  }

 private:
  PixelShader shader_;
  const raster::TriangleSetup* tri_ = nullptr;
};

// Every triangle of the tile, in submission order, span by span through `shader`.
template <class SpanShader>
HWY_INLINE uint64_t ShadeTileSpans(const raster::TileTriangles& tris, raster::TileBuffer* fb, SpanShader&& shader) {
  uint64_t shaded = 0;
  tris.ForEach([&](const raster::TriangleSetup& tri, auto&& walk) {
    shader.BeginTriangle(tri, tris.rect);
    walk([&](int y, int x0, int x1) { shaded += shader.ShadeSpan(y, x0, x1, fb->ColorRow(y), fb->DepthRow(y)); });
  });
  return shaded;
}

}  // namespace fastshade::shade::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // FASTSHADE_SHADE_TILE_KERNEL_INL_H_
