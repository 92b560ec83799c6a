// Flat shading: one colour per triangle, lit once in setup with the face normal.
#if defined(FASTSHADE_SHADE_FLAT_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef FASTSHADE_SHADE_FLAT_INL_H_
#undef FASTSHADE_SHADE_FLAT_INL_H_
#else
#define FASTSHADE_SHADE_FLAT_INL_H_
#endif

#include "shade/span_common-inl.h"
#include "shade/tile_kernel-inl.h"

HWY_BEFORE_NAMESPACE();
namespace fastshade::shade::HWY_NAMESPACE {

class FlatShader {
 public:
  struct Row {};
  void BeginTriangle(const raster::TriangleSetup& tri) { color_ = tri.flatColor; }
  Row BeginRow(const raster::TriangleSetup&, int) const { return {}; }
  VU Shade(const Row&, VF) const { return hn::Set(DU(), color_); }

 private:
  uint32_t color_ = 0;
};

template <>
struct TileKernel<Method::kFace> {
  static uint64_t Shade(const FrameShading&, const raster::TileTriangles& tris, raster::TileBuffer* fb) {
    return ShadeTileSpans(tris, fb, PerPixel<FlatShader>());
  }
};

}  // namespace fastshade::shade::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // FASTSHADE_SHADE_FLAT_INL_H_
