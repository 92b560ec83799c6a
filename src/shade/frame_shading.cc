#include "shade/frame_shading.h"

#include <algorithm>
#include <cmath>

#include "shade/highlight.h"

namespace fastshade::shade {
namespace {

// The unit vector of a finite, non-zero direction, scaled by its largest component first
// so that squaring neither underflows ((1e-30, 0, 0)) nor overflows ((1e30, 1e30, 0)).
Vec3 LightDirection(Vec3 d) {
  const float m = std::max({std::abs(d.x), std::abs(d.y), std::abs(d.z)});
  return Normalize(Vec3{d.x / m, d.y / m, d.z / m});
}

}  // namespace

FrameShading ResolveFrameShading(const Scene& scene, Vec3 toViewer) {
  FrameShading shading;
  const ShadingModel model = scene.shading.model;
  const Method requested =
      scene.shading.method.empty() ? DefaultMethod(model) : FindMethod(model, scene.shading.method).value();
  shading.perspectiveCorrect = scene.shading.perspective_correct;
  // A transparent background is no colour and alpha 0, so that the samples' sums hold the
  // covered samples' colours alone and their alpha counts them.
  shading.background = scene.background_mode == BackgroundMode::kTransparent ? 0u : PackColor(scene.background);
  for (const DirectionalLight& l : scene.lights) {
    const Vec3 L = LightDirection(l.direction);
    shading.lights.push_back({L, Normalize(L + toViewer), l.color});
  }
  shading.method = ResolveMethod(requested, shading.perspectiveCorrect, int(shading.lights.size()));
  shading.sceneAmbient = scene.ambient;
  for (const Model& m : scene.models) {
    const Material& mat = m.material;
    // A model with vertex colours: each vertex's or triangle's colour replaces ambient and
    // diffuse (WithColor), so the frame material holds the largest, white, from which the
    // Phong methods' bounds are computed and stay bounds for every colour.
    const bool colored = !m.mesh.colors.empty();
    const Vec3 diffuse = colored ? Vec3{1, 1, 1} : mat.diffuse, ambient = colored ? Vec3{1, 1, 1} : mat.ambient;
    shading.materials.push_back({Mul(ambient, scene.ambient), diffuse, mat.specular, mat.shininess});
  }
  // The default evaluator is the requested method's (a fallback keeps it).
  shading.specular = ResolveSpecular(scene.shading.specular, scene.shading.specular_tolerance, Info(requested).specular,
                                     &shading.materials);
  // Adaptive shading (METHODS.md §9): the cutoffs need the resolved specular evaluators.
  shading.adaptive = scene.shading.adaptive;
  if (shading.adaptive) shading.specularCutoff = AdaptiveCutoffs(shading.materials, shading.lights);
  if (model == ShadingModel::kPhong) {
    shading.methodTolerance = scene.shading.tolerance;
    for (const FrameMaterial& m : shading.materials)
      shading.phongBounds.push_back(
          MakePhongMaterialBounds(m, shading.lights.data(), int(shading.lights.size()), shading.methodTolerance));
  }
  return shading;
}

}  // namespace fastshade::shade
