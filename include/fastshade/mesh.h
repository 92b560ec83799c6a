#pragma once

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "fastshade/material.h"
#include "fastshade/math.h"

namespace fastshade {

// An indexed triangle mesh in object space. Triangles are counter-clockwise when seen
// from their front. normals has one unit normal per position (always filled by the
// loaders: from the file when it has them, else smooth angle-weighted normals).
//
// Vertex colours (`colors`, empty or one per position, linear RGB in [0, 1]) are the
// diffuse and ambient coefficient of their vertex in place of the material's (a file's
// material colour already multiplied in by the loader); the material keeps its specular
// terms. Flat shading takes a face's mean colour, Gouraud each vertex's, and Phong the
// triangle's mean colour (docs/scene-format.md, "Vertex colours").
//
// Materials from the file (OBJ's MTL, glTF's materials, those assimp reads): `materials`
// lists them and triangle_materials gives each triangle's index into it; both empty when
// the file names none (the model's material then applies to every triangle).
struct Mesh {
  std::vector<Vec3> positions;
  std::vector<Vec3> normals;
  std::vector<uint32_t> indices;  // 3 per triangle
  std::vector<Vec3> colors;       // empty, or one per position
  std::vector<Material> materials;
  std::vector<uint16_t> triangle_materials;  // empty, or one per triangle

  size_t TriangleCount() const { return indices.size() / 3; }
};

// The most materials a mesh may list (triangle_materials' range).
inline constexpr size_t kMaxMeshMaterials = 65535;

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
// Degenerate (zero-area) triangles contribute nothing. With colours, vertices are welded
// by position for the normals and split again where their corners' colours differ, so
// that a colour seam is no shading seam.
void ComputeSmoothNormals(Mesh& mesh, float creaseAngleDegrees = 180.0f);

// Checks indices in range, finite positions and normals, colours (none or one per
// position, each in [0, 1]), and triangle_materials (empty or
// one per triangle, each in range); throws Error naming `source`.
void ValidateMesh(const Mesh& mesh, const std::string& source);

// A mesh with file materials as one mesh per material it uses, in the order of
// `materials`, each with only the vertices its triangles use (renumbered in order of first
// use) and its triangles in their order; a mesh without them as itself. The renderer
// draws one material per model, so a model file's materials become models of their own.
struct MaterialPart {
  Mesh mesh;  // without materials
  Material material;
};
std::vector<MaterialPart> SplitByMaterial(const Mesh& mesh, const Material& fallback);

}  // namespace fastshade
