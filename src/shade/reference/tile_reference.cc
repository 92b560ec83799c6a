#include "shade/reference/tile_reference.h"

#include <array>
#include <utility>

#include "shade/reference/gouraud_reference.h"
#include "shade/reference/phong_reference.h"

namespace fastshade::shade {
namespace {

using ReferenceKernel = uint64_t (*)(const FrameShading&, const raster::TileTriangles&, raster::TileBuffer*);

template <size_t... I>
constexpr std::array<ReferenceKernel, kNumMethods> MakeReferenceKernels(std::index_sequence<I...>) {
  return {&reference::TileKernelReference<Method(I)>::Shade...};
}
constexpr std::array<ReferenceKernel, kNumMethods> kReferenceKernels =
    MakeReferenceKernels(std::make_index_sequence<kNumMethods>());

}  // namespace

uint64_t ShadeTileReference(const FrameShading& s, const raster::TileTriangles& tris, raster::TileBuffer* fb) {
  return kReferenceKernels[size_t(s.method)](s, tris, fb);
}

uint64_t ShadeGouraudSpanReference(Method method, const raster::TriangleSetup& tri, int y, int x0, int x1,
                                   uint32_t* color, float* depth) {
  if (method != Method::kGouraudReference && method != Method::kHighlight)
    return reference::SpanStepped(method, tri, reference::Fixed3(tri), y, x0, x1, color, depth);
  // The float plane per pixel, as TileKernelReference<kGouraudReference>.
  const int dy = y - tri.oy;
  const float zRow = tri.depth.Row(dy);
  const float row[3] = {tri.planes[0].Row(dy), tri.planes[1].Row(dy), tri.planes[2].Row(dy)};
  uint64_t shaded = 0;
  for (int x = x0; x < x1; ++x) {
    const int dx = x - tri.ox;
    shaded += reference::DepthTestAndWrite(
        tri, zRow, x,
        [&] {
          return PackColor(ToByte(tri.planes[0].At(row[0], dx)), ToByte(tri.planes[1].At(row[1], dx)),
                           ToByte(tri.planes[2].At(row[2], dx)));
        },
        color, depth);
  }
  return shaded;
}

}  // namespace fastshade::shade
