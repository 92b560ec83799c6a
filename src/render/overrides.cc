// The settings over a scene (include/fastshade/overrides.h).
#include "fastshade/overrides.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "fastshade/error.h"
#include "geometry/auto_view.h"
#include "shade/specular.h"

namespace fastshade {

namespace {

std::string Lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

LoadOptions LoadOptionsOf(const SceneOverrides& o) {
  LoadOptions load;
  load.crease_angle_deg = o.creaseAngle;
  load.max_triangles = o.maxTriangles;
  load.max_face_vertices = o.maxFaceVertices;
  load.warning = o.warning;
  return load;
}

Scene LoadSceneWithOverrides(const SceneOverrides& o) {
  const LoadOptions load = LoadOptionsOf(o);
  Scene scene;
  SceneSource source = SceneSource::kSceneFile;
  if (o.input.empty()) {
    scene = BuiltinScene();
  } else if (Lower(std::filesystem::path(o.input).extension().string()) == ".json") {
    scene = LoadScene(o.input, load);
  } else {
    scene = SceneFromModel(o.input, load);
    source = SceneSource::kModel;
  }
  ApplyOverrides(scene, o, source);
  return scene;
}

// The ranges and names of the values were checked by the caller (the command's CLI11
// validators, the Python module's argument checks); what depends on the scene is checked
// here.
void ApplyOverrides(Scene& scene, const SceneOverrides& o, SceneSource source) {
  if (o.width > 0) {
    scene.width = o.width;
    scene.height = o.height;
  }
  if (o.shading) {
    if (*o.shading != scene.shading.model) scene.shading.method.clear();  // the scene's method was for another model
    scene.shading.model = *o.shading;
  }
  if (!o.method.empty()) scene.shading.method = o.method;
  if (!o.specular.empty()) {
    try {
      shade::ParseSpecular(o.specular);
    } catch (const Error& e) {
      throw UsageError(std::string("--specular: ") + e.what());
    }
    scene.shading.specular = o.specular;
  }
  if (o.specularTolerance) scene.shading.specular_tolerance = *o.specularTolerance;
  if (o.tolerance) scene.shading.tolerance = *o.tolerance;
  if (o.shininess)
    for (Model& m : scene.models) m.material.shininess = *o.shininess;
  if (o.color.size() == 3)
    for (Model& m : scene.models) {
      m.material.ambient = m.material.diffuse = {o.color[0], o.color[1], o.color[2]};
      m.mesh.colors.clear();  // over the file's vertex colours too
    }
  if (o.background.size() == 3) scene.background = {o.background[0], o.background[1], o.background[2]};
  if (o.backgroundMode) scene.background_mode = *o.backgroundMode;
  if (o.samples) scene.samples = *o.samples;
  if (o.perspectiveCorrect) scene.shading.perspective_correct = true;
  if (o.orthographic) scene.projection = Projection::kOrthographic;
  if (o.adaptive) scene.shading.adaptive = true;
  if (o.up) scene.up = *o.up;
  const bool moved = !o.view.empty() || o.azimuth || o.elevation || o.zoom;
  if (moved && scene.camera)
    throw UsageError(std::string(!o.view.empty() ? "--view"
                                 : o.azimuth     ? "--azimuth"
                                 : o.elevation   ? "--elevation"
                                                 : "--zoom") +
                     ": " + (o.input.empty() ? std::string("the scene") : o.input) +
                     " sets its own camera; the view options place the automatic camera");
  if (!o.view.empty()) scene.view = *ParseViewPreset(o.view);  // the validator checked the name
  if (o.azimuth) scene.view.azimuth_deg = *o.azimuth;
  if (o.elevation) scene.view.elevation_deg = *o.elevation;
  if (o.zoom) scene.view.zoom = *o.zoom;
  // A model file's light is the automatic one: it turns with the camera. A scene's lights
  // are where the scene puts them.
  if (source == SceneSource::kModel) {
    for (DirectionalLight& light : scene.lights)
      light.direction = TurnWithView(light.direction, AutoView{}, scene.view);
    if (o.up || moved) DrawSidesForAutoView(scene);  // the sides the new view sees
  }
  if (o.cull) scene.cull = *o.cull;
  if (o.twoSided) scene.two_sided = true;
  // Reject an unknown method as a usage error before any work.
  const auto methods = SupportedMethods(scene.shading.model);
  if (!o.method.empty() && std::find(methods.begin(), methods.end(), o.method) == methods.end()) {
    std::string list;
    for (const auto& m : methods) list += (list.empty() ? "" : ", ") + m;
    throw UsageError("--method: unknown method '" + o.method + "' for " + ToString(scene.shading.model) +
                     " shading (supported: " + list + ")");
  }
}

}  // namespace fastshade
