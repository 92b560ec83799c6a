// Screen-space meshes for the rasterization tests: triangles given directly in pixels.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "raster/setup.h"

namespace fastshade::scenes {

// A grid of (cols+1) x (rows+1) points over [x0, x1] x [y0, y1], interior points jittered
// by up to `jitter` of a cell, each cell split into two triangles along an alternating
// diagonal, 3 vertices each. Edges shared by two cells are the same points, so the mesh is
// watertight; a jitter below 1/4 keeps every cell convex, so no triangle folds over its
// neighbour. makeVertex(x, y, rng) gives the vertex at a point (its depth, attributes).
template <class MakeVertex>
std::vector<raster::ScreenVertex> JitteredGrid(int cols, int rows, double x0, double y0, double x1, double y1,
                                               double jitter, uint32_t seed, MakeVertex&& makeVertex) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  const double cw = (x1 - x0) / cols, ch = (y1 - y0) / rows;
  std::vector<raster::ScreenVertex> pts;
  for (int j = 0; j <= rows; ++j)
    for (int i = 0; i <= cols; ++i) {
      const bool border = i == 0 || j == 0 || i == cols || j == rows;
      const double x = x0 + i * cw + (border ? 0 : u(rng) * cw), y = y0 + j * ch + (border ? 0 : u(rng) * ch);
      pts.push_back(makeVertex(x, y, rng));
    }
  std::vector<raster::ScreenVertex> tris;
  auto P = [&](int i, int j) { return pts[size_t(j) * (cols + 1) + i]; };
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i) {
      const int corners[2][6][2] = {{{0, 0}, {1, 0}, {0, 1}, {1, 0}, {1, 1}, {0, 1}},
                                    {{0, 0}, {1, 0}, {1, 1}, {0, 0}, {1, 1}, {0, 1}}};
      for (const auto& c : corners[(i + j) % 2]) tris.push_back(P(i + c[0], j + c[1]));
    }
  return tris;
}

}  // namespace fastshade::scenes
