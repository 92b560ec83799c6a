#include "fastshade/mesh.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "fastshade/error.h"
#include "geometry/face_geometry.h"
#include "geometry/weld.h"
#include "util/parallel.h"

namespace fastshade {

namespace {

// Bit pattern of a float with -0 folded into +0, so that positions that compare equal
// also weld (and sort) together.
uint32_t FloatKey(float f) { return detail::FoldedBits(f); }

struct Key3 {
  uint32_t x, y, z;
  auto operator<=>(const Key3&) const = default;
  std::array<uint32_t, 3> Array() const { return {x, y, z}; }
};

Key3 KeyOf(Vec3 v) { return {FloatKey(v.x), FloatKey(v.y), FloatKey(v.z)}; }

std::string Format3(Vec3 v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%g, %g, %g)", v.x, v.y, v.z);
  return buf;
}

using geometry::FaceGeometry;

FaceGeometry FaceOf(const Mesh& mesh, size_t t) {
  return geometry::FaceGeometryOf(mesh.positions[mesh.indices[3 * t]], mesh.positions[mesh.indices[3 * t + 1]],
                mesh.positions[mesh.indices[3 * t + 2]]);
}

size_t Workers() { return static_cast<size_t>(std::max(1, parallel::MaxConcurrency())); }

// Fully smooth normals of a welded mesh: each vertex sums, in corner order, its corners'
// face normals weighted by corner angle. Parallel without changing that order: worker p
// owns the vertices [V*p/P, V*(p+1)/P) and walks all triangles, doing the face math only
// for triangles with a corner it owns. Vertices are numbered in order of first use, so
// a triangle's corners are almost always owned by one worker and little is done twice.
void SmoothFully(Mesh& mesh) {
  const size_t vertexCount = mesh.positions.size();
  const size_t triangleCount = mesh.TriangleCount();
  detail::ResizeFresh(mesh.normals, vertexCount);
  const size_t parts = std::clamp<size_t>(triangleCount / 8192, 1, Workers());
  std::vector<std::vector<uint32_t>> unresolved(parts);  // sums that cancelled
  parallel::For(size_t{0}, parts, [&](size_t p) {
    const auto lo = static_cast<uint32_t>(vertexCount * p / parts);
    const auto hi = static_cast<uint32_t>(vertexCount * (p + 1) / parts);
    Vec3* sum = mesh.normals.data();
    const uint32_t* idx = mesh.indices.data();
    // Blocks of triangles with an owned corner get their face geometry on whole SIMD
    // vectors (ComputeFaceGeometry: the same bits as FaceGeometryOf), then add in order.
    constexpr size_t kBlock = 64;
    FaceGeometry faces[kBlock];
    for (size_t t0 = 0; t0 < triangleCount; t0 += kBlock) {
      const size_t count = std::min(kBlock, triangleCount - t0);
      // Whether the block has an owned corner, as a count so that the loop vectorizes
      // (a bool would be one compare and branch a corner).
      uint32_t owned = 0;
      for (size_t i = 3 * t0; i < 3 * (t0 + count); ++i) owned += idx[i] - lo < hi - lo;
      if (owned == 0) continue;
      geometry::ComputeFaceGeometry(mesh.positions.data(), idx + 3 * t0, count, faces);
      for (size_t t = t0; t < t0 + count; ++t) {
        const uint32_t a = idx[3 * t], b = idx[3 * t + 1], c = idx[3 * t + 2];
        const FaceGeometry& face = faces[t - t0];
        if (a - lo < hi - lo) sum[a] = sum[a] + face.normal * face.weight[0];
        if (b - lo < hi - lo) sum[b] = sum[b] + face.normal * face.weight[1];
        if (c - lo < hi - lo) sum[c] = sum[c] + face.normal * face.weight[2];
      }
    }
    for (uint32_t v = lo; v < hi; ++v) {
      const Vec3 n = Normalize(sum[v]);
      sum[v] = n;
      if (Dot(n, n) == 0.0f) unresolved[p].push_back(v);
    }
  });
  // A vertex whose sum cancels, or whose faces are all degenerate, takes the normal of its
  // first non-degenerate face in corner order, else +y. Never zero or NaN. Rare: one
  // sequential pass for all of them.
  std::vector<uint8_t> pending;
  size_t left = 0;
  for (const auto& list : unresolved) {
    for (uint32_t v : list) {
      if (pending.empty()) pending.assign(vertexCount, 0);
      pending[v] = 1;
      ++left;
    }
  }
  for (size_t t = 0; t < triangleCount && left > 0; ++t) {
    bool any = false;
    for (int k = 0; k < 3; ++k) any = any || pending[mesh.indices[3 * t + k]];
    if (!any) continue;
    const FaceGeometry face = FaceOf(mesh, t);
    if (Dot(face.normal, face.normal) == 0.0f) continue;
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = mesh.indices[3 * t + k];
      if (pending[v]) {
        pending[v] = 0;
        --left;
        mesh.normals[v] = face.normal;
      }
    }
  }
  if (left > 0) {
    for (size_t v = 0; v < vertexCount; ++v) {
      if (pending[v]) mesh.normals[v] = Vec3(0, 1, 0);
    }
  }
}

// With a crease: each corner sums the faces around its vertex whose normal is within the
// crease angle of its own face's normal, and corners of a vertex with equal results share
// an output vertex. Cost is the sum of squared valences, fine for meshes (valence ~6).
void SmoothWithCrease(Mesh& mesh, float creaseAngleDegrees) {
  const size_t groupCount = mesh.positions.size();
  const size_t triangleCount = mesh.TriangleCount();
  const size_t cornerCount = mesh.indices.size();
  std::vector<Vec3> faceNormal(triangleCount);
  std::vector<float> cornerWeight(cornerCount, 0.0f);
  parallel::For(size_t{0}, triangleCount, [&](size_t t) {
    const FaceGeometry face = FaceOf(mesh, t);
    faceNormal[t] = face.normal;
    for (int k = 0; k < 3; ++k) cornerWeight[3 * t + k] = face.weight[k];
  });

  // Corners of each vertex, as a CSR list, in corner order.
  std::vector<uint32_t> groupStart(groupCount + 1, 0);
  for (size_t c = 0; c < cornerCount; ++c) ++groupStart[mesh.indices[c] + 1];
  for (size_t g = 0; g < groupCount; ++g) groupStart[g + 1] += groupStart[g];
  std::vector<uint32_t> groupCorners(cornerCount);
  {
    std::vector<uint32_t> fill(groupStart.begin(), groupStart.end() - 1);
    for (size_t c = 0; c < cornerCount; ++c) {
      groupCorners[fill[mesh.indices[c]]++] = static_cast<uint32_t>(c);
    }
  }

  // The normal a corner gets when its sum cancels or all its faces are degenerate: its own
  // face's normal, else any non-degenerate neighbour's, else +y. Never zero or NaN.
  auto fallback = [&](uint32_t corner, size_t g) {
    const Vec3 own = faceNormal[corner / 3];
    if (Dot(own, own) > 0.0f) return own;
    for (uint32_t i = groupStart[g]; i < groupStart[g + 1]; ++i) {
      const Vec3 n = faceNormal[groupCorners[i] / 3];
      if (Dot(n, n) > 0.0f) return n;
    }
    return Vec3(0, 1, 0);
  };

  const float cosCrease =
      static_cast<float>(std::cos(std::max(0.0f, creaseAngleDegrees) * M_PI / 180.0)) - 1e-6f;
  std::vector<Vec3> cornerNormal(cornerCount);
  std::vector<uint32_t> slotOfCorner(cornerCount);
  std::vector<uint32_t> slotsOfGroup(groupCount);
  // Vertices are independent: parallel over them, each with its own scratch list. Corners
  // whose faces share one normal (flat fans) reuse one sum.
  parallel::ForRanges(0, groupCount, 4096, [&](size_t lo, size_t hi) {
    std::vector<uint32_t> sorted;
    for (size_t g = lo; g < hi; ++g) {
      const uint32_t begin = groupStart[g], end = groupStart[g + 1];
      sorted.assign(groupCorners.begin() + begin, groupCorners.begin() + end);
      std::sort(sorted.begin(), sorted.end(), [&](uint32_t a, uint32_t b) {
        const Key3 ka = KeyOf(faceNormal[a / 3]), kb = KeyOf(faceNormal[b / 3]);
        return ka != kb ? ka < kb : a < b;
      });
      for (size_t i = 0; i < sorted.size(); ++i) {
        const uint32_t c = sorted[i];
        const Vec3 own = faceNormal[c / 3];
        if (i > 0 && KeyOf(faceNormal[sorted[i - 1] / 3]) == KeyOf(own)) {
          cornerNormal[c] = cornerNormal[sorted[i - 1]];
          continue;
        }
        const bool degenerate = Dot(own, own) == 0.0f;
        Vec3 sum;
        for (uint32_t j = begin; j < end; ++j) {
          const uint32_t other = groupCorners[j];
          const Vec3 n = faceNormal[other / 3];
          // A degenerate corner has no direction of its own; it takes the smooth normal.
          if (degenerate || Dot(n, own) >= cosCrease) sum = sum + n * cornerWeight[other];
        }
        Vec3 n = Normalize(sum);
        if (Dot(n, n) == 0.0f) n = fallback(c, g);
        cornerNormal[c] = n;
      }
      // Dedupe equal normals among the vertex's corners: sorted by normal, each run is
      // one slot (numbered within the vertex here, globally below).
      std::sort(sorted.begin(), sorted.end(), [&](uint32_t a, uint32_t b) {
        const Key3 ka = KeyOf(cornerNormal[a]), kb = KeyOf(cornerNormal[b]);
        return ka != kb ? ka < kb : a < b;
      });
      uint32_t slots = 0;
      for (size_t i = 0; i < sorted.size(); ++i) {
        if (i == 0 || KeyOf(cornerNormal[sorted[i]]) != KeyOf(cornerNormal[sorted[i - 1]])) {
          ++slots;
        }
        slotOfCorner[sorted[i]] = slots - 1;
      }
      slotsOfGroup[g] = slots;
    }
  });
  std::vector<uint32_t> slotBase(groupCount + 1, 0);
  for (size_t g = 0; g < groupCount; ++g) slotBase[g + 1] = slotBase[g] + slotsOfGroup[g];

  // Output vertices are numbered in order of first use by the triangles.
  std::vector<Vec3> outPositions, outNormals;
  outPositions.reserve(slotBase[groupCount]);
  outNormals.reserve(slotBase[groupCount]);
  constexpr uint32_t kUnset = UINT32_MAX;
  std::vector<uint32_t> outOfSlot(slotBase[groupCount], kUnset);
  std::vector<uint32_t> outIndices(cornerCount);
  for (size_t c = 0; c < cornerCount; ++c) {
    const uint32_t s = slotBase[mesh.indices[c]] + slotOfCorner[c];
    if (outOfSlot[s] == kUnset) {
      outOfSlot[s] = static_cast<uint32_t>(outPositions.size());
      outPositions.push_back(mesh.positions[mesh.indices[c]]);
      outNormals.push_back(cornerNormal[c]);
    }
    outIndices[c] = outOfSlot[s];
  }
  mesh.positions = std::move(outPositions);
  mesh.normals = std::move(outNormals);
  mesh.indices = std::move(outIndices);
}

}  // namespace

Bounds ComputeBounds(const Mesh& mesh) {
  Bounds b;
  for (const Vec3& p : mesh.positions) b.Extend(p);
  return b;
}

void ComputeSmoothNormals(Mesh& mesh, float creaseAngleDegrees) {
  const size_t vertexCount = mesh.positions.size();
  if (mesh.indices.size() % 3 != 0) {
    throw Error("ComputeSmoothNormals: index count " + std::to_string(mesh.indices.size()) +
                " is not a multiple of 3");
  }
  for (uint32_t index : mesh.indices) {
    if (index >= vertexCount) {
      throw Error("ComputeSmoothNormals: vertex index " + std::to_string(index) +
                  " out of range (" + std::to_string(vertexCount) + " vertices)");
    }
  }
  // Weld: corners at bit-identical positions become one vertex, numbered in order of first
  // use (unreferenced vertices drop out). Loaders and users often split a vertex for
  // reasons that do not matter for shading (texture seams, per-material meshes, STL's
  // unshared corners); smoothing across those splits is what "smooth normals" means to a
  // viewer.
  const Vec3* positions = mesh.positions.data();
  const uint32_t* indices = mesh.indices.data();
  std::vector<Vec3> cornerColors;
  if (!mesh.colors.empty()) {
    cornerColors.resize(mesh.indices.size());
    for (size_t c = 0; c < mesh.indices.size(); ++c) cornerColors[c] = mesh.colors[indices[c]];
    mesh.colors.clear();
  }
  std::vector<uint32_t> welded(mesh.indices.size());
  const std::vector<uint32_t> first = detail::WeldCorners<3>(
      mesh.indices.size(), [&](size_t c) { return KeyOf(positions[indices[c]]).Array(); },
      welded.data());
  std::vector<Vec3> weldedPositions(first.size());
  for (size_t v = 0; v < first.size(); ++v) weldedPositions[v] = positions[indices[first[v]]];
  mesh.positions = std::move(weldedPositions);
  mesh.indices = std::move(welded);
  detail::SmoothNormalsOfWelded(mesh, creaseAngleDegrees);
  if (!cornerColors.empty()) detail::SplitVerticesByCornerColor(mesh, cornerColors);
}

namespace detail {

void SplitVerticesByCornerColor(Mesh& mesh, const std::vector<Vec3>& cornerColors) {
  const uint32_t* indices = mesh.indices.data();
  const Vec3* colors = cornerColors.data();
  std::vector<uint32_t> split(mesh.indices.size());
  const std::vector<uint32_t> first = WeldCorners<4>(
      mesh.indices.size(),
      [&](size_t c) {
        return WeldKey<4>{indices[c], FoldedBits(colors[c].x), FoldedBits(colors[c].y), FoldedBits(colors[c].z)};
      },
      split.data());
  std::vector<Vec3> positions(first.size()), normals(first.size()), outColors(first.size());
  for (size_t v = 0; v < first.size(); ++v) {
    positions[v] = mesh.positions[indices[first[v]]];
    normals[v] = mesh.normals[indices[first[v]]];
    outColors[v] = colors[first[v]];
  }
  mesh.positions = std::move(positions);
  mesh.normals = std::move(normals);
  mesh.colors = std::move(outColors);
  mesh.indices = std::move(split);
}

void SmoothNormalsOfWelded(Mesh& mesh, float creaseAngleDegrees) {
  if (!(creaseAngleDegrees < 180.0f)) {
    SmoothFully(mesh);
  } else {
    SmoothWithCrease(mesh, creaseAngleDegrees);
  }
}

}  // namespace detail

namespace {

// The first i in [0, n) with bad(i), or n: blocks in parallel, each first tested by a
// branch-free pass (which the compiler vectorizes) and searched only when it has one.
// ValidateMesh reads every index, position and normal of a mesh, in the loader and again
// in the renderer; every mesh it passes has no bad item, so the fast pass is all.
template <class Bad>
size_t FirstBad(size_t n, const Bad& bad) {
  constexpr size_t kBlock = 16384;
  std::atomic<size_t> first{n};
  parallel::ForRanges(0, n, kBlock, [&](size_t lo, size_t hi) {
    bool any = false;
    for (size_t i = lo; i < hi; ++i) any |= bad(i);
    if (!any) return;
    size_t i = lo;
    while (!bad(i)) ++i;
    size_t seen = first.load();
    while (i < seen && !first.compare_exchange_weak(seen, i)) {
    }
  });
  return first.load();
}

// Not inf or NaN, from the bits (all exponent bits set), so that the test vectorizes.
bool NonFiniteBits(Vec3 v) {
  uint32_t b[3];
  std::memcpy(b, &v, sizeof b);
  constexpr uint32_t kExp = 0x7f800000u;
  return ((b[0] & kExp) == kExp) | ((b[1] & kExp) == kExp) | ((b[2] & kExp) == kExp);
}

}  // namespace

void ValidateMesh(const Mesh& mesh, const std::string& source) {
  const std::string prefix = source + ": ";
  if (mesh.indices.size() % 3 != 0) {
    throw Error(prefix + "index count " + std::to_string(mesh.indices.size()) +
                " is not a multiple of 3");
  }
  const size_t vertexCount = mesh.positions.size();
  const uint32_t* indices = mesh.indices.data();
  const size_t i = FirstBad(mesh.indices.size(), [&](size_t k) { return indices[k] >= vertexCount; });
  if (i < mesh.indices.size()) {
    throw Error(prefix + "triangle " + std::to_string(i / 3) + " has vertex index " +
                std::to_string(mesh.indices[i]) + " out of range (" +
                std::to_string(vertexCount) + " vertices)");
  }
  auto requireFinite = [&](const std::vector<Vec3>& values, const char* what) {
    const Vec3* v = values.data();
    const size_t bad = FirstBad(values.size(), [&](size_t k) { return NonFiniteBits(v[k]); });
    if (bad < values.size()) {
      throw Error(prefix + "vertex " + std::to_string(bad) + " has a non-finite " + what + " " + Format3(v[bad]));
    }
  };
  requireFinite(mesh.positions, "position");
  if (mesh.normals.size() != vertexCount) {
    throw Error(prefix + std::to_string(mesh.normals.size()) + " normals for " +
                std::to_string(vertexCount) + " vertices");
  }
  requireFinite(mesh.normals, "normal");
  if (!mesh.colors.empty()) {
    if (mesh.colors.size() != vertexCount)
      throw Error(prefix + std::to_string(mesh.colors.size()) + " colours for " + std::to_string(vertexCount) +
                  " vertices");
    const Vec3* c = mesh.colors.data();
    const size_t bad = FirstBad(mesh.colors.size(), [&](size_t k) {
      return !(c[k].x >= 0.0f && c[k].x <= 1.0f && c[k].y >= 0.0f && c[k].y <= 1.0f && c[k].z >= 0.0f && c[k].z <= 1.0f);
    });
    if (bad < mesh.colors.size())
      throw Error(prefix + "vertex " + std::to_string(bad) + " has colour " + Format3(c[bad]) + " outside [0, 1]");
  }
  if (!mesh.triangle_materials.empty() && mesh.triangle_materials.size() != mesh.TriangleCount())
    throw Error(prefix + std::to_string(mesh.triangle_materials.size()) + " triangle materials for " +
                std::to_string(mesh.TriangleCount()) + " triangles");
  if (mesh.materials.size() > kMaxMeshMaterials)
    throw Error(prefix + std::to_string(mesh.materials.size()) + " materials, more than " +
                std::to_string(kMaxMeshMaterials));
  for (size_t t = 0; t < mesh.triangle_materials.size(); ++t)
    if (mesh.triangle_materials[t] >= mesh.materials.size())
      throw Error(prefix + "triangle " + std::to_string(t) + " has material " +
                  std::to_string(mesh.triangle_materials[t]) + " out of range (" +
                  std::to_string(mesh.materials.size()) + " materials)");
  for (size_t m = 0; m < mesh.materials.size(); ++m) {
    const Material& mat = mesh.materials[m];
    if (NonFiniteBits(mat.ambient) || NonFiniteBits(mat.diffuse) || NonFiniteBits(mat.specular) ||
        !(mat.shininess >= 0.0f && std::isfinite(mat.shininess)))
      throw Error(prefix + "material " + std::to_string(m) + " needs finite colours and shininess >= 0");
  }
}

std::vector<MaterialPart> SplitByMaterial(const Mesh& mesh, const Material& fallback) {
  std::vector<MaterialPart> parts;
  if (mesh.triangle_materials.empty()) {
    parts.push_back({Mesh{mesh.positions, mesh.normals, mesh.indices, mesh.colors, {}, {}}, fallback});
    return parts;
  }
  std::vector<size_t> triangles(mesh.materials.size(), 0);
  for (uint16_t m : mesh.triangle_materials) ++triangles[m];
  std::vector<int> partOf(mesh.materials.size(), -1);
  for (size_t m = 0; m < mesh.materials.size(); ++m) {
    if (triangles[m] == 0) continue;
    partOf[m] = int(parts.size());
    parts.push_back({Mesh{}, mesh.materials[m]});
    parts.back().mesh.indices.reserve(3 * triangles[m]);
  }
  // The triangles grouped by material in their order (a counting sort), then each part's
  // vertices numbered in order of first use; numberIn is reset only where the part used it,
  // so the whole split is linear in the mesh.
  std::vector<size_t> start(mesh.materials.size() + 1, 0);
  for (size_t m = 0; m < mesh.materials.size(); ++m) start[m + 1] = start[m] + triangles[m];
  std::vector<uint32_t> order(mesh.triangle_materials.size());
  std::vector<size_t> next(start.begin(), start.end() - 1);
  for (size_t t = 0; t < mesh.triangle_materials.size(); ++t) order[next[mesh.triangle_materials[t]]++] = uint32_t(t);
  std::vector<uint32_t> numberIn(mesh.positions.size(), UINT32_MAX);
  for (size_t m = 0; m < mesh.materials.size(); ++m) {
    if (partOf[m] < 0) continue;
    Mesh& part = parts[size_t(partOf[m])].mesh;
    std::vector<uint32_t> used;
    for (size_t i = start[m]; i < start[m + 1]; ++i) {
      const size_t t = order[i];
      for (size_t k = 0; k < 3; ++k) {
        const uint32_t v = mesh.indices[t * 3 + k];
        if (numberIn[v] == UINT32_MAX) {
          numberIn[v] = uint32_t(part.positions.size());
          used.push_back(v);
          part.positions.push_back(mesh.positions[v]);
          part.normals.push_back(mesh.normals[v]);
          if (!mesh.colors.empty()) part.colors.push_back(mesh.colors[v]);
        }
        part.indices.push_back(numberIn[v]);
      }
    }
    for (uint32_t v : used) numberIn[v] = UINT32_MAX;
  }
  return parts;
}

}  // namespace fastshade
