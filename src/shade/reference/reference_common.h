// The scalar reference of the tile kernels: the same spans as the SIMD kernels, shaded one
// pixel at a time in plain C++ with the formulas they vectorize (and std::pow for the
// specular power). TileKernelReference<M> is method M's (shade/methods.h), specialized in
// this folder's headers; tile_reference.cc builds the dispatch table over the registry.
// Tests compare every SIMD target against it.
#pragma once

#include <cstdint>

#include "raster/bin.h"
#include "raster/setup.h"
#include "raster/tile.h"
#include "shade/frame_shading.h"
#include "shade/lighting.h"
#include "shade/methods.h"

namespace fastshade::shade::reference {

using raster::TriangleSetup;

// Method M's scalar tile kernel: shades `tris` into `fb` (placed at the tile and cleared)
// and returns the pixels written. A method of the registry without a specialization fails
// to compile where the table is built.
template <Method M>
struct TileKernelReference {
  static_assert(M != M, "this method of shade/methods.h has no scalar reference (TileKernelReference<M>)");
};

// Depth test LESS (the first drawn wins a tie) and the write of pixel x with color(),
// called only when it is visible: the scalar meaning of DepthTestAndStore
// (span_common-inl.h). Returns whether the pixel was written.
template <class ColorFn>
bool DepthTestAndWrite(const TriangleSetup& tri, float zRow, int x, ColorFn&& color, uint32_t* colorRow,
                       float* depthRow) {
  const float z = tri.depth.At(zRow, x - tri.ox);
  if (!(z < depthRow[x])) return false;
  depthRow[x] = z;
  colorRow[x] = color();
  return true;
}

// A span of one triangle's row y: its plane values at the row and where it writes.
struct ReferenceSpan {
  const TriangleSetup* tri;
  int y;
  float rowValues[raster::kMaxPlanes];
  float zRow;
  uint32_t* colorRow;
  float* depthRow;

  ReferenceSpan(const TriangleSetup& t, int row, raster::TileBuffer* fb)
      : tri(&t), y(row), zRow(t.depth.Row(row - t.oy)), colorRow(fb->ColorRow(row)), depthRow(fb->DepthRow(row)) {
    for (int k = 0; k < raster::kMaxPlanes; ++k) rowValues[k] = t.planes[k].Row(row - t.oy);
  }
  // Interpolated attribute k at pixel x (divided by the 1/w plane with perspective).
  float Attr(int k, int x, bool perspective) const {
    const int dx = x - tri->ox;
    const float v = tri->planes[k].At(rowValues[k], dx);
    return perspective ? v / tri->planes[3].At(rowValues[3], dx) : v;
  }
  // Pixels [px0, px1) depth-tested, each written with colorAt(x); returns those written.
  template <class ColorAt>
  uint64_t Fill(int px0, int px1, ColorAt&& colorAt) const {
    uint64_t shaded = 0;
    for (int x = px0; x < px1; ++x)
      shaded += DepthTestAndWrite(
          *tri, zRow, x, [&] { return colorAt(x); }, colorRow, depthRow);
    return shaded;
  }
};

// Every span of every triangle of the tile, in submission order:
// beginTriangle(tri) once per triangle, then shadeSpan(const ReferenceSpan&, x0, x1).
template <class BeginFn, class SpanFn>
uint64_t ForEachReferenceSpan(const raster::TileTriangles& tris, raster::TileBuffer* fb, BeginFn&& beginTriangle,
                              SpanFn&& shadeSpan) {
  uint64_t shaded = 0;
  tris.ForEach([&](const TriangleSetup& tri, auto&& walk) {
    beginTriangle(tri);
    walk([&](int y, int x0, int x1) { shaded += shadeSpan(ReferenceSpan(tri, y, fb), x0, x1); });
  });
  return shaded;
}

// The exact Phong pixel: the interpolated normal normalized, the full model (the
// diffuse-only model on a triangle flagged kNoHighlight, as PhongShader).
inline uint32_t PhongPixel(const FrameShading& s, const ReferenceSpan& span, int x) {
  const bool persp = s.perspectiveCorrect;
  const Vec3 n = Normalize(Vec3{span.Attr(0, x, persp), span.Attr(1, x, persp), span.Attr(2, x, persp)});
  return PackColor(ShadeBlinnPhong(n, TriangleMaterial(s.materials.data(), s.sceneAmbient, *span.tri), s.lights.data(),
                                   int(s.lights.size()), nullptr,
                                   !(span.tri->flags & raster::kNoHighlight)));
}

}  // namespace fastshade::shade::reference
