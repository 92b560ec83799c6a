// The cell control of the accelerated Phong methods (METHODS.md §6–§8, docs/PHONG.md),
// shared by their SIMD tile kernels (phong_methods-inl.h) and their scalar references.
#pragma once

#include <algorithm>

#include "raster/setup.h"
#include "raster/tile.h"
#include "shade/frame_shading.h"
#include "shade/phong_blocks.h"

namespace fastshade::shade {

// The control of an accelerated Phong method for one triangle in one tile, shared by the
// SIMD tile worker and the scalar reference: the frame's constants (context) and, per cell
// of kPhongCell x kPhongCell pixels of the tile, whether the cell's part of the triangle's
// bounding box passes the method's bound as a whole (AcceptPhongPatch on the
// rectangle's corners, the planes evaluated as the span shaders evaluate them), decided on
// first use.
class PhongTileCells {
 public:
  struct Cell {
    int state = 0;                       // 0: not decided yet; 1: passes; -1: fails
    int x0 = 0, x1 = 0, y0 = 0, y1 = 0;  // the rectangle, inclusive
    Vec3 intensity[4];                   // hybrid: unclamped at (x0, y0), (x1, y0), (x0, y1), (x1, y1)
  };
  static constexpr int kCell = kPhongCell;
  static constexpr int kCells = raster::kTileSize / kCell;
  static constexpr int kMinCellArea = kCell * kCell / 2;

  void Begin(const FrameShading& s, const raster::TriangleSetup& tri, const raster::TileRect& r) {
    tri_ = &tri;
    context_.method = s.method;
    context_.tolerance = s.methodTolerance;
    if (tri.flags & raster::kTriangleColor) {  // only then a copy of the material
      material_ = TriangleMaterial(s.materials.data(), s.sceneAmbient, tri);
      context_.material = &material_;
    } else {
      context_.material = &s.materials[tri.material];
    }
    context_.bounds = &s.phongBounds[tri.material];
    context_.lights = s.lights.data();
    context_.numLights = int(s.lights.size());
    context_.specular = !(tri.flags & raster::kNoHighlight);  // adaptive shading: diffuse only
    x0_ = std::max(tri.minX, r.x0), x1_ = std::min(tri.maxX, r.x1) - 1;
    y0_ = std::max(tri.minY, r.y0), y1_ = std::min(tri.maxY, r.y1) - 1;
    tileX0_ = r.x0, tileY0_ = r.y0;
    for (Cell& c : cells_) c.state = 0;
  }
  const PhongSpanContext& context() const { return context_; }
  // Whether every pixel of the triangle here is shaded exactly anyway: too narrow for a
  // span of kPhongMinSpan and for a cell of kMinCellArea (most triangles of a dense mesh).
  bool Trivial() const {
    const int w = x1_ - x0_ + 1, h = y1_ - y0_ + 1;
    return w < kPhongMinSpan && w * std::min(h, kCell) < kMinCellArea;
  }

  // The linear normal at pixel (x, y).
  Vec3 NormalAt(int x, int y) const {
    const raster::Plane* p = tri_->planes;
    const int dy = y - tri_->oy, dx = x - tri_->ox;
    return {p[0].At(p[0].Row(dy), dx), p[1].At(p[1].Row(dy), dx), p[2].At(p[2].Row(dy), dx)};
  }

  // The cell of pixel (x, y) of the triangle in this tile.
  const Cell& At(int x, int y) {
    const int cx = (x - tileX0_) / kCell, cy = (y - tileY0_) / kCell;
    Cell& c = cells_[cy * kCells + cx];
    if (c.state != 0) return c;
    c.x0 = std::max(x0_, tileX0_ + cx * kCell), c.x1 = std::min(x1_, tileX0_ + cx * kCell + kCell - 1);
    c.y0 = std::max(y0_, tileY0_ + cy * kCell), c.y1 = std::min(y1_, tileY0_ + cy * kCell + kCell - 1);
    // Deciding a cell costs four exact ends and a bound, about as much as shading a
    // rectangle of kMinCellArea pixels exactly: not worth it for a smaller rectangle, whose
    // pixels take the blocks (or, in spans shorter than kPhongMinSpan, the exact shader).
    if ((c.x1 - c.x0 + 1) * (c.y1 - c.y0 + 1) < kMinCellArea) {
      c.state = -1;
      return c;
    }
    PhongEnd corners[4];
    int i = 0;
    for (int py : {c.y0, c.y1})
      for (int px : {c.x0, c.x1}) corners[i++] = EvalPhongEnd(context_, px, NormalAt(px, py));
    c.state = AcceptPhongPatch(context_, corners) ? 1 : -1;
    for (int k = 0; k < 4; ++k) c.intensity[k] = corners[k].intensity;
    return c;
  }

  // Span [x0, x1) of row y in pieces, in order: fn(px0, px1, cell) for a piece within one
  // passing cell, fn(px0, px1, nullptr) for a run of failing cells (shaded by blocks).
  template <class Fn>
  void ForEachPiece(int y, int x0, int x1, Fn&& fn) {
    int failStart = -1;
    for (int px = x0; px < x1;) {
      const int end = std::min(x1, tileX0_ + ((px - tileX0_) / kCell + 1) * kCell);
      const Cell& c = At(px, y);
      if (c.state > 0) {
        if (failStart >= 0) fn(failStart, px, static_cast<const Cell*>(nullptr)), failStart = -1;
        fn(px, end, &c);
      } else if (failStart < 0) {
        failStart = px;
      }
      px = end;
    }
    if (failStart >= 0) fn(failStart, x1, static_cast<const Cell*>(nullptr));
  }

  // Hybrid in a passing cell: the intensity at the cell's left and right columns on row y,
  // interpolated between its corners (the bilinear form's first step), and 1/(x1 − x0).
  // Scalar meaning of a pixel: I(x) = left + (x − x0)·(right − left)·inv.
  static void HybridRow(const Cell& c, int y, Vec3* left, Vec3* right, float* inv) {
    const float ty = c.y1 > c.y0 ? float(y - c.y0) / float(c.y1 - c.y0) : 0.0f;
    *left = c.intensity[0] + (c.intensity[2] - c.intensity[0]) * ty;
    *right = c.intensity[1] + (c.intensity[3] - c.intensity[1]) * ty;
    *inv = c.x1 > c.x0 ? 1.0f / float(c.x1 - c.x0) : 0.0f;
  }

 private:
  const raster::TriangleSetup* tri_ = nullptr;
  PhongSpanContext context_;
  FrameMaterial material_;  // a coloured triangle's (TriangleMaterial); context_.material then points here
  int x0_ = 0, x1_ = -1, y0_ = 0, y1_ = -1, tileX0_ = 0, tileY0_ = 0;
  Cell cells_[kCells * kCells];
};

}  // namespace fastshade::shade
