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
  std::vector<Vec3> normal;       // unit world-space normals (phong, gouraud)
  std::vector<Vec3> colorFront;   // lit intensity, clamped (gouraud)
  std::vector<Vec3> colorBack;    // lit with the flipped normal (gouraud, two-sided)
  // Adaptive gouraud: bit 0, the front colour kept a specular term; bit 1, the back colour.
  std::vector<uint8_t> fullModel;
};

struct VertexLighting {
  ShadingModel model;
  bool twoSided;
  const shade::FrameMaterial* material;
  const shade::FrameLight* lights;
  int numLights;
  // Adaptive shading (gouraud): the material's row of shade::AdaptiveCutoffs, or null.
  const float* specularCutoff = nullptr;
};

// Fills `out` for every vertex of `mesh`, in parallel chunks (oneTBB).
void TransformVerts(const Mesh& mesh, const Mat4& clipFromObject, const Mat4& worldFromObject,
                    const VertexLighting& lighting, VertexStream* out);

}  // namespace fastshade::geometry
