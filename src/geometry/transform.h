// The vertex stage: object space to clip space, normals to world space, and per-vertex
// lighting for Gouraud shading.
#pragma once

#include <vector>

#include "fastshade/mesh.h"
#include "fastshade/scene.h"
#include "shade/lighting.h"

namespace fastshade::geometry {

struct VertexStream {
  std::vector<Vec4> clip;         // clip-space positions
  std::vector<Vec3> world;        // world-space positions (flat shading's face normals)
  std::vector<Vec3> normal;       // unit world-space normals (phong)
  std::vector<Vec3> colorFront;   // lit intensity, clamped (gouraud)
  std::vector<Vec3> colorBack;    // lit with the flipped normal (gouraud, two-sided)
};

struct VertexLighting {
  ShadingModel model;
  bool twoSided;
  const shade::FrameMaterial* material;
  const shade::FrameLight* lights;
  int numLights;
};

// Fills `out` for every vertex of `mesh`, in parallel chunks (oneTBB).
void TransformVerts(const Mesh& mesh, const Mat4& clipFromObject, const Mat4& worldFromObject,
                    const VertexLighting& lighting, VertexStream* out);

}  // namespace fastshade::geometry
