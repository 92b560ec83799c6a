// The scalar references of the Phong methods: exact per pixel (also fast-rsqrt's reference:
// its only difference is the rounding of the reciprocal square root), and the accelerated
// methods (METHODS.md §6–§8) on the same cells and blocks as their SIMD kernels
// (PhongTileCells, ForEachPhongBlock), each pixel of a passing cell or block from its
// corners or ends (slerp in closed form, the reference of the recurrence), the others
// exactly.
#pragma once

#include <cstdint>

#include "shade/phong_blocks.h"
#include "shade/phong_cells.h"
#include "shade/reference/reference_common.h"

namespace fastshade::shade::reference {

template <>
struct TileKernelReference<Method::kPhongExact> {
  static uint64_t Shade(const FrameShading& s, const raster::TileTriangles& tris, raster::TileBuffer* fb) {
    return ForEachReferenceSpan(
        tris, fb, [](const TriangleSetup&) {},
        [&](const ReferenceSpan& span, int x0, int x1) {
          return span.Fill(x0, x1, [&](int x) { return PhongPixel(s, span, x); });
        });
  }
};
template <>
struct TileKernelReference<Method::kFastRsqrt> : TileKernelReference<Method::kPhongExact> {};

// The Blinn-Phong colour of normal n as the blocks compute it: from its dot products.
inline uint32_t PhongFromNormal(const PhongSpanContext& c, Vec3 n) {
  float ndl[kPhongMaxLights], ndh[kPhongMaxLights];
  for (int i = 0; i < c.numLights; ++i) ndl[i] = Dot(n, c.lights[i].L), ndh[i] = Dot(n, c.lights[i].H);
  return PackColor(BlinnPhongFromDots(*c.material, c.lights, c.numLights, ndl, ndh, c.specular));
}

// Span [x0, x1) in blocks (ForEachPhongBlock), each from its ends or exactly.
inline uint64_t PhongBlocksReference(const FrameShading& s, const PhongSpanContext& c, const ReferenceSpan& span,
                                     int x0, int x1) {
  auto normalAt = [&](int x) { return Vec3{span.Attr(0, x, false), span.Attr(1, x, false), span.Attr(2, x, false)}; };
  uint64_t shaded = 0;
  ForEachPhongBlock(c, x0, x1, normalAt, [&](int px0, int px1, const PhongEnd* a, const PhongEnd* b) {
    auto exact = [&](int x) { return PhongPixel(s, span, x); };
    if (!a) {
      shaded += span.Fill(px0, px1, exact);
      return;
    }
    const float inv = b->x > a->x ? 1.0f / float(b->x - a->x) : 0.0f;
    switch (c.method) {
      case Method::kAdaptiveNormalize: {
        const Vec3 d = (b->n - a->n) * inv;
        shaded += span.Fill(px0, px1, [&](int x) {
          const float t = float(x - a->x);
          return PhongFromNormal(c, Vec3{a->n.x + t * d.x, a->n.y + t * d.y, a->n.z + t * d.z});
        });
        return;
      }
      case Method::kHybrid: {
        const Vec3 d = (b->intensity - a->intensity) * inv;
        shaded += span.Fill(px0, px1, [&](int x) {
          const float t = float(x - a->x);
          const Vec3 i0 = a->intensity;
          return PackColor(Vec3{i0.x + t * d.x, i0.y + t * d.y, i0.z + t * d.z});
        });
        return;
      }
      case Method::kSlerp: {
        const SlerpBasis basis = MakeSlerpBasis(a->n, b->n, b->x - a->x);
        shaded += span.Fill(px0, px1, [&](int x) {
          float ndl[kPhongMaxLights], ndh[kPhongMaxLights];
          for (int i = 0; i < c.numLights; ++i)
            ndl[i] = SlerpDot(basis, c.lights[i].L, x - a->x), ndh[i] = SlerpDot(basis, c.lights[i].H, x - a->x);
          return PackColor(BlinnPhongFromDots(*c.material, c.lights, c.numLights, ndl, ndh, c.specular));
        });
        return;
      }
      default:
        shaded += span.Fill(px0, px1, exact);
        return;
    }
  });
  return shaded;
}

template <Method M>
requires(M == Method::kAdaptiveNormalize || M == Method::kSlerp || M == Method::kHybrid) struct TileKernelReference<M> {
  static uint64_t Shade(const FrameShading& s, const raster::TileTriangles& tris, raster::TileBuffer* fb) {
    PhongTileCells cells;
    return ForEachReferenceSpan(
        tris, fb, [&](const TriangleSetup& tri) { cells.Begin(s, tri, tris.rect); },
        [&](const ReferenceSpan& span, int x0, int x1) -> uint64_t {
          PhongSpanContext c = cells.context();
          if constexpr (M == Method::kSlerp) {
            bool all = true;
            cells.ForEachPiece(span.y, x0, x1, [&](int, int, const PhongTileCells::Cell* cell) { all = all && cell; });
            c.patchPasses = all;
            return PhongBlocksReference(s, c, span, x0, x1);
          }
          uint64_t shaded = 0;
          cells.ForEachPiece(span.y, x0, x1, [&](int px0, int px1, const PhongTileCells::Cell* cell) {
            if (!cell) {
              shaded += PhongBlocksReference(s, c, span, px0, px1);
            } else if constexpr (M == Method::kAdaptiveNormalize) {
              // The linear normal, unnormalized.
              shaded += span.Fill(px0, px1, [&](int x) {
                return PhongFromNormal(c, Vec3{span.Attr(0, x, false), span.Attr(1, x, false), span.Attr(2, x, false)});
              });
            } else {
              Vec3 left, right;  // hybrid: bilinear in the cell
              float inv;
              PhongTileCells::HybridRow(*cell, span.y, &left, &right, &inv);
              const Vec3 d = (right - left) * inv;
              shaded += span.Fill(px0, px1, [&](int x) {
                const float t = float(x - cell->x0);
                return PackColor(Vec3{left.x + t * d.x, left.y + t * d.y, left.z + t * d.z});
              });
            }
          });
          return shaded;
        });
  }
};

}  // namespace fastshade::shade::reference
