// What every stage after the vertex transform needs of a frame's shading, resolved once per
// frame from the scene: the method to run (after the registry's fallbacks), the lights and
// materials with their constants, and the background.
#pragma once

#include <cstdint>
#include <vector>

#include "fastshade/scene.h"
#include "raster/setup.h"
#include "shade/lighting.h"
#include "shade/methods.h"
#include "shade/phong_blocks.h"

namespace fastshade::shade {

struct FrameShading {
  // The method the tile kernels run (shade/methods.h): the scene's, resolved for the
  // frame's perspective and light count (ResolveMethod). Its model is the frame's.
  Method method = Method::kPhongExact;
  ShadingModel Model() const { return Info(method).model; }

  // The Phong methods' intensity tolerance (ShadingOptions::tolerance) and each material's
  // error-bound constants (phong_blocks.h; Phong frames only).
  float methodTolerance = 1.0f / 255.0f;
  std::vector<PhongMaterialBounds> phongBounds;
  bool perspectiveCorrect = false;
  // Adaptive shading (ShadingOptions::adaptive): per material m and light l the cutoff
  // specularCutoff[m * lights.size() + l] of AdaptiveCutoffs; empty when off.
  bool adaptive = false;
  std::vector<float> specularCutoff;
  std::vector<FrameMaterial> materials;
  // The specular evaluator every material uses (each with its own constants, spec).
  SpecularKind specular = SpecularKind::kExact;
  std::vector<FrameLight> lights;
  Vec3 sceneAmbient{};  // the scene's ambient light (WithColor)
  uint32_t background = 0xFF000000u;

  // The adaptive cutoffs of material m (one per light), or null when adaptive shading is off.
  const float* CutoffsOf(size_t m) const { return adaptive ? specularCutoff.data() + m * lights.size() : nullptr; }
};

// The colour a triangle carries in flatColor with raster::kTriangleColor, unpacked: the
// bytes over 255 (8 bits a channel, what model files store).
inline Vec3 UnpackTriangleColor(uint32_t c) {
  return {float(c & 0xFF) / 255.0f, float((c >> 8) & 0xFF) / 255.0f, float((c >> 16) & 0xFF) / 255.0f};
}

// The material a Phong triangle is shaded with: its frame material, or with
// raster::kTriangleColor that material with the triangle's colour as its diffuse and
// ambient coefficient.
inline FrameMaterial TriangleMaterial(const FrameMaterial* materials, Vec3 sceneAmbient,
                                      const raster::TriangleSetup& tri) {
  const FrameMaterial& m = materials[tri.material];
  return (tri.flags & raster::kTriangleColor) ? WithColor(m, UnpackTriangleColor(tri.flatColor), sceneAmbient) : m;
}

// The frame's shading for `scene` (valid: ValidateScene) seen from direction toViewer (the
// viewer at infinity: the unit vector from the scene toward the camera).
FrameShading ResolveFrameShading(const Scene& scene, Vec3 toViewer);

}  // namespace fastshade::shade
