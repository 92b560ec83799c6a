#include "fastshade/mesh.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "fastshade/error.h"

namespace fastshade {

namespace {

// Bit pattern of a float with -0 folded into +0, so that positions that compare equal
// also weld (and sort) together.
uint32_t FloatKey(float f) {
  if (f == 0.0f) f = 0.0f;
  uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}

struct Key3 {
  uint32_t x, y, z;
  auto operator<=>(const Key3&) const = default;
};

Key3 KeyOf(Vec3 v) { return {FloatKey(v.x), FloatKey(v.y), FloatKey(v.z)}; }

bool IsFinite(Vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

std::string Format3(Vec3 v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%g, %g, %g)", v.x, v.y, v.z);
  return buf;
}

uint64_t Mix(uint64_t h) {
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdull;
  h ^= h >> 33;
  h *= 0xc4ceb9fe1a85ec53ull;
  h ^= h >> 33;
  return h;
}

uint64_t Hash(const Key3& k) { return Mix((uint64_t{k.x} << 32 | k.y) ^ Mix(k.z)); }

// Weld: group id per vertex, equal for vertices at bit-identical positions, numbered in
// vertex order. Loaders and users often split a vertex for reasons that do not matter for
// shading (texture seams, per-material meshes, STL's unshared corners); smoothing across
// those splits is what "smooth normals" means to a viewer. An open-addressing hash table
// (not a sort) because this runs on every loaded model: ~3M vertices for a 1M-triangle STL.
std::vector<uint32_t> WeldByPosition(const std::vector<Vec3>& positions, uint32_t* groupCount) {
  const size_t n = positions.size();
  const size_t capacity = std::bit_ceil(std::max<size_t>(16, 2 * n));
  const size_t mask = capacity - 1;
  constexpr uint32_t kEmpty = UINT32_MAX;
  std::vector<uint32_t> table(capacity, kEmpty);  // a vertex index per used slot
  std::vector<uint32_t> group(n);
  uint32_t groups = 0;
  for (size_t i = 0; i < n; ++i) {
    const Key3 key = KeyOf(positions[i]);
    for (size_t slot = Hash(key) & mask;; slot = (slot + 1) & mask) {
      if (table[slot] == kEmpty) {
        table[slot] = static_cast<uint32_t>(i);
        group[i] = groups++;
        break;
      }
      if (KeyOf(positions[table[slot]]) == key) {
        group[i] = group[table[slot]];
        break;
      }
    }
  }
  *groupCount = groups;
  return group;
}

}  // namespace

void Bounds::Extend(Vec3 p) {
  lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
  hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
}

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
  const size_t triangleCount = mesh.TriangleCount();
  const size_t cornerCount = mesh.indices.size();

  uint32_t groupCount = 0;
  const std::vector<uint32_t> group = WeldByPosition(mesh.positions, &groupCount);

  // Unit face normals and corner angles. A zero (or non-finite) cross product marks a
  // degenerate face: its normal stays zero and its weights 0, so it adds nothing anywhere.
  std::vector<Vec3> faceNormal(triangleCount);
  std::vector<float> cornerWeight(cornerCount, 0.0f);
  for (size_t t = 0; t < triangleCount; ++t) {
    double p[3][3];
    for (int k = 0; k < 3; ++k) {
      const Vec3 v = mesh.positions[mesh.indices[3 * t + k]];
      p[k][0] = v.x, p[k][1] = v.y, p[k][2] = v.z;
    }
    double e1[3], e2[3];
    for (int i = 0; i < 3; ++i) e1[i] = p[1][i] - p[0][i], e2[i] = p[2][i] - p[0][i];
    const double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                         e1[0] * e2[1] - e1[1] * e2[0]};
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (!(len > 0.0) || !std::isfinite(len)) continue;
    faceNormal[t] = Vec3(static_cast<float>(n[0] / len), static_cast<float>(n[1] / len),
                         static_cast<float>(n[2] / len));
    // |a x b| is twice the area at every corner, so angle_k = atan2(len, dot of the two
    // edges leaving corner k): robust for thin triangles, unlike acos.
    for (int k = 0; k < 3; ++k) {
      const double* a = p[k];
      const double* b = p[(k + 1) % 3];
      const double* c = p[(k + 2) % 3];
      const double dot = (b[0] - a[0]) * (c[0] - a[0]) + (b[1] - a[1]) * (c[1] - a[1]) +
                         (b[2] - a[2]) * (c[2] - a[2]);
      cornerWeight[3 * t + k] = static_cast<float>(std::atan2(len, dot));
    }
  }

  // Corners of each welded vertex, as a CSR list.
  std::vector<uint32_t> groupStart(size_t{groupCount} + 1, 0);
  for (size_t c = 0; c < cornerCount; ++c) ++groupStart[group[mesh.indices[c]] + 1];
  for (uint32_t g = 0; g < groupCount; ++g) groupStart[g + 1] += groupStart[g];
  std::vector<uint32_t> groupCorners(cornerCount);
  {
    std::vector<uint32_t> fill(groupStart.begin(), groupStart.end() - 1);
    for (size_t c = 0; c < cornerCount; ++c) {
      groupCorners[fill[group[mesh.indices[c]]]++] = static_cast<uint32_t>(c);
    }
  }

  // The normal a corner gets when its sum cancels or all its faces are degenerate: its own
  // face's normal, else any non-degenerate neighbour's, else +y. Never zero or NaN.
  auto fallback = [&](uint32_t corner, uint32_t g) {
    const Vec3 own = faceNormal[corner / 3];
    if (Dot(own, own) > 0.0f) return own;
    for (uint32_t i = groupStart[g]; i < groupStart[g + 1]; ++i) {
      const Vec3 n = faceNormal[groupCorners[i] / 3];
      if (Dot(n, n) > 0.0f) return n;
    }
    return Vec3(0, 1, 0);
  };

  // Output vertices are numbered in order of first use by the triangles, which keeps the
  // index stream's locality; unreferenced input vertices are dropped.
  std::vector<Vec3> outPositions, outNormals;
  std::vector<uint32_t> outIndices(cornerCount);
  outPositions.reserve(groupCount);
  outNormals.reserve(groupCount);

  if (!(creaseAngleDegrees < 180.0f)) {
    // Fully smooth: one normal per welded vertex.
    std::vector<Vec3> sum(groupCount);
    for (size_t c = 0; c < cornerCount; ++c) {
      sum[group[mesh.indices[c]]] =
          sum[group[mesh.indices[c]]] + faceNormal[c / 3] * cornerWeight[c];
    }
    constexpr uint32_t kUnset = UINT32_MAX;
    std::vector<uint32_t> outOfGroup(groupCount, kUnset);
    for (size_t c = 0; c < cornerCount; ++c) {
      const uint32_t g = group[mesh.indices[c]];
      if (outOfGroup[g] == kUnset) {
        Vec3 n = Normalize(sum[g]);
        if (Dot(n, n) == 0.0f) n = fallback(static_cast<uint32_t>(c), g);
        outOfGroup[g] = static_cast<uint32_t>(outPositions.size());
        outPositions.push_back(mesh.positions[mesh.indices[c]]);
        outNormals.push_back(n);
      }
      outIndices[c] = outOfGroup[g];
    }
  } else {
    // With a crease: each corner sums the faces around its vertex whose normal is within
    // the crease angle of its own face's normal. Cost is the sum of squared valences,
    // fine for meshes (valence ~6); corners whose faces share one normal (flat fans)
    // reuse one sum.
    const float cosCrease =
        static_cast<float>(std::cos(std::max(0.0f, creaseAngleDegrees) * M_PI / 180.0)) - 1e-6f;
    std::vector<Vec3> cornerNormal(cornerCount);
    std::vector<uint32_t> sorted;
    for (uint32_t g = 0; g < groupCount; ++g) {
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
    }
    // Dedupe equal (position, normal) corners. Sorting each vertex's corners by normal
    // makes equal normals adjacent; each run becomes one output slot.
    std::vector<uint32_t> slotOfCorner(cornerCount);
    uint32_t slots = 0;
    for (uint32_t g = 0; g < groupCount; ++g) {
      sorted.assign(groupCorners.begin() + groupStart[g], groupCorners.begin() + groupStart[g + 1]);
      std::sort(sorted.begin(), sorted.end(), [&](uint32_t a, uint32_t b) {
        const Key3 ka = KeyOf(cornerNormal[a]), kb = KeyOf(cornerNormal[b]);
        return ka != kb ? ka < kb : a < b;
      });
      for (size_t i = 0; i < sorted.size(); ++i) {
        if (i == 0 || KeyOf(cornerNormal[sorted[i]]) != KeyOf(cornerNormal[sorted[i - 1]])) {
          ++slots;
        }
        slotOfCorner[sorted[i]] = slots - 1;
      }
    }
    constexpr uint32_t kUnset = UINT32_MAX;
    std::vector<uint32_t> outOfSlot(slots, kUnset);
    for (size_t c = 0; c < cornerCount; ++c) {
      const uint32_t s = slotOfCorner[c];
      if (outOfSlot[s] == kUnset) {
        outOfSlot[s] = static_cast<uint32_t>(outPositions.size());
        outPositions.push_back(mesh.positions[mesh.indices[c]]);
        outNormals.push_back(cornerNormal[c]);
      }
      outIndices[c] = outOfSlot[s];
    }
  }

  mesh.positions = std::move(outPositions);
  mesh.normals = std::move(outNormals);
  mesh.indices = std::move(outIndices);
}

void ValidateMesh(const Mesh& mesh, const std::string& source) {
  const std::string prefix = source + ": ";
  if (mesh.indices.size() % 3 != 0) {
    throw Error(prefix + "index count " + std::to_string(mesh.indices.size()) +
                " is not a multiple of 3");
  }
  const size_t vertexCount = mesh.positions.size();
  for (size_t i = 0; i < mesh.indices.size(); ++i) {
    if (mesh.indices[i] >= vertexCount) {
      throw Error(prefix + "triangle " + std::to_string(i / 3) + " has vertex index " +
                  std::to_string(mesh.indices[i]) + " out of range (" +
                  std::to_string(vertexCount) + " vertices)");
    }
  }
  for (size_t i = 0; i < vertexCount; ++i) {
    if (!IsFinite(mesh.positions[i])) {
      throw Error(prefix + "vertex " + std::to_string(i) + " has a non-finite position " +
                  Format3(mesh.positions[i]));
    }
  }
  if (mesh.normals.size() != vertexCount) {
    throw Error(prefix + std::to_string(mesh.normals.size()) + " normals for " +
                std::to_string(vertexCount) + " vertices");
  }
  for (size_t i = 0; i < vertexCount; ++i) {
    if (!IsFinite(mesh.normals[i])) {
      throw Error(prefix + "vertex " + std::to_string(i) + " has a non-finite normal " +
                  Format3(mesh.normals[i]));
    }
  }
}

}  // namespace fastshade
