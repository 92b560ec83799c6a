#pragma once

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "fastshade/math.h"

namespace fastshade {

// An indexed triangle mesh in object space. Triangles are counter-clockwise when seen
// from their front. normals has one unit normal per position (always filled by the
// loaders: from the file when it has them, else smooth angle-weighted normals).
struct Mesh {
  std::vector<Vec3> positions;
  std::vector<Vec3> normals;
  std::vector<uint32_t> indices;  // 3 per triangle

  size_t TriangleCount() const { return indices.size() / 3; }
};

struct Bounds {
  Vec3 lo{1e30f, 1e30f, 1e30f};
  Vec3 hi{-1e30f, -1e30f, -1e30f};
  bool Empty() const { return lo.x > hi.x; }
  // Inline: the automatic camera extends a box by every position of every model.
  void Extend(Vec3 p) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
};

Bounds ComputeBounds(const Mesh& mesh);

// Replaces mesh.normals by smooth normals: each face adds its unit normal weighted by its
// corner angle to its three vertices. Faces meeting at more than creaseAngleDegrees get
// separate vertices (the mesh is split there); 180 or more means fully smooth.
// Degenerate (zero-area) triangles contribute nothing.
void ComputeSmoothNormals(Mesh& mesh, float creaseAngleDegrees = 180.0f);

// Checks indices in range, finite positions and normals; throws Error naming `source`.
void ValidateMesh(const Mesh& mesh, const std::string& source);

}  // namespace fastshade
