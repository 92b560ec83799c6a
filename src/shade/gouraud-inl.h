// Gouraud shading, method "reference": the intensity plane of METHODS.md §1 evaluated per
// pixel (row value + ΔI_h · dx), lit per vertex in the vertex stage; also the kernel of the
// "highlight" method's pieces, and of every Gouraud method with perspective.
#if defined(FASTSHADE_SHADE_GOURAUD_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef FASTSHADE_SHADE_GOURAUD_INL_H_
#undef FASTSHADE_SHADE_GOURAUD_INL_H_
#else
#define FASTSHADE_SHADE_GOURAUD_INL_H_
#endif

#include "shade/span_common-inl.h"
#include "shade/tile_kernel-inl.h"

HWY_BEFORE_NAMESPACE();
namespace fastshade::shade::HWY_NAMESPACE {

// kPerspective: the planes hold I/w and 1/w; a pixel's intensity is their quotient.
template <bool kPerspective>
class GouraudShader {
 public:
  using Row = AttributeRow;  // r, g, b
  void BeginTriangle(const raster::TriangleSetup& tri) { tri_ = &tri; }
  Row BeginRow(const raster::TriangleSetup& tri, int dy) const { return BeginAttributeRow<kPerspective>(tri, dy); }
  VU Shade(const Row& row, VF dx) const {
    VF r, g, b;
    EvalAttributes<kPerspective>(*tri_, row, dx, &r, &g, &b);
    return PackColor(r, g, b);
  }

 private:
  const raster::TriangleSetup* tri_ = nullptr;
};

template <>
struct TileKernel<Method::kGouraudReference> {
  static uint64_t Shade(const FrameShading& s, const raster::TileTriangles& tris, raster::TileBuffer* fb) {
    return s.perspectiveCorrect ? ShadeTileSpans(tris, fb, PerPixel<GouraudShader<true>>())
                                : ShadeTileSpans(tris, fb, PerPixel<GouraudShader<false>>());
  }
};

// The highlight method's pieces are ordinary triangles (shade/highlight_split.h).
template <>
struct TileKernel<Method::kHighlight> : TileKernel<Method::kGouraudReference> {};

}  // namespace fastshade::shade::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // FASTSHADE_SHADE_GOURAUD_INL_H_
