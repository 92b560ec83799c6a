// The vertex stage: object space to clip space, normals to world space, and per-vertex
// lighting for Gouraud shading.
#pragma once

#include <vector>

#include "fastshade/mesh.h"
#include "fastshade/scene.h"
#include "shade/lighting.h"

namespace fastshade::render {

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
  Vec3 sceneAmbient{};  // the scene's ambient light, for a vertex colour's ambient term
};

// What the vertex stage computes for one vertex (the fields its model uses).
struct TransformedVertex {
  Vec4 clip;
  Vec3 world;                   // flat
  Vec3 normal;                  // phong, gouraud
  Vec3 colorFront, colorBack;   // gouraud (back: two-sided)
  uint8_t fullModel = 0;        // adaptive gouraud
};

// The vertex stage's constants for one model.
struct VertexTransform {
  Mat4 clipFromObject, worldFromObject;
  // Normals transform by the inverse transpose of the upper 3x3 (non-uniform scale).
  Mat4 normalFromObject;
  VertexLighting lighting;

  VertexTransform(const Mat4& clipFromObject_, const Mat4& worldFromObject_, const VertexLighting& lighting_)
      : clipFromObject(clipFromObject_),
        worldFromObject(worldFromObject_),
        normalFromObject(worldFromObject_.Inverse().Transpose()),
        lighting(lighting_) {}
};

// A vertex's clip-space position.
inline Vec4 ClipPosition(const VertexTransform& t, Vec3 p) { return t.clipFromObject * Vec4{p.x, p.y, p.z, 1.0f}; }

// Everything of TransformVertex but the clip position: the triangle stage computes that
// first, to cull before it pays for normals and lighting. `color`: the vertex's colour
// (Mesh::colors), which replaces the material's diffuse and ambient coefficients; null:
// the material's.
inline TransformedVertex ShadeVertex(const VertexTransform& t, Vec3 p, Vec3 objectNormal, const Vec3* color = nullptr) {
  TransformedVertex v;
  const VertexLighting& lighting = t.lighting;
  if (lighting.model == ShadingModel::kFlat) {
    v.world = t.worldFromObject.TransformPoint(p);
    return v;
  }
  // Gouraud keeps the normal too: the highlight method splits triangles by it.
  v.normal = Normalize(t.normalFromObject.TransformVector(objectNormal));
  if (lighting.model != ShadingModel::kGouraud) return v;
  // Adaptive shading: a vertex leaves out each light's specular term below its cutoff
  // (half a level in all), which moves every interpolated pixel by less than that.
  const float* cut = lighting.specularCutoff;
  const auto light = [&](const shade::FrameMaterial& m) {
    v.colorFront = shade::ShadeBlinnPhong(v.normal, m, lighting.lights, lighting.numLights, cut);
    if (lighting.twoSided) v.colorBack = shade::ShadeBlinnPhong(-v.normal, m, lighting.lights, lighting.numLights, cut);
  };
  // Only a coloured vertex builds a material of its own.
  if (color) {
    light(shade::WithColor(*lighting.material, *color, lighting.sceneAmbient));
  } else {
    light(*lighting.material);
  }
  if (cut)
    v.fullModel = uint8_t(shade::SpecularKept(v.normal, lighting.lights, lighting.numLights, cut) |
                          (lighting.twoSided && shade::SpecularKept(-v.normal, lighting.lights, lighting.numLights, cut))
                              << 1);
  return v;
}

// One vertex: object position (and normal, unless flat; colour or null) to what
// TransformVerts stores.
inline TransformedVertex TransformVertex(const VertexTransform& t, Vec3 p, Vec3 objectNormal,
                                         const Vec3* color = nullptr) {
  TransformedVertex v = ShadeVertex(t, p, objectNormal, color);
  v.clip = ClipPosition(t, p);
  return v;
}

// Whether the triangle stage should transform each corner itself (TransformVertex, the
// same numbers) instead of reading a stream: when at least half the corners have a vertex
// of their own, as in a mesh of facet normals (an STL: one vertex per corner), the
// stream's memory traffic (28-64 bytes a vertex, fresh memory written once and read
// once) costs more than transforming a vertex up to twice.
inline bool TransformPerCorner(const Mesh& mesh) { return 2 * mesh.positions.size() >= mesh.indices.size(); }

// Fills `out` for every vertex of `mesh`, in parallel chunks (oneTBB).
void TransformVerts(const Mesh& mesh, const VertexTransform& transform, VertexStream* out);

}  // namespace fastshade::render
