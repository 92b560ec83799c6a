// Settings over a scene: what the options of `fastshade render`, `bench`, `thumbnail` and
// `batch` and the keyword arguments of the Python module change. One definition, so that
// the command and the module draw the same picture from the same settings.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "fastshade/io.h"
#include "fastshade/scene.h"

namespace fastshade {

struct SceneOverrides {
  std::string input;          // SCENE.json, a model file, or empty for the built-in scene
  int width = 0, height = 0;  // --size WIDTHxHEIGHT; 0: the scene's
  std::optional<ShadingModel> shading;
  std::string method;
  std::string specular;                    // --specular NAME[:PARAM]
  std::optional<float> specularTolerance;  // --specular-tolerance
  std::optional<float> tolerance;          // --tolerance (Phong methods)
  std::optional<float> shininess;
  std::vector<float> background;                 // --background R,G,B; empty: the scene's
  std::optional<BackgroundMode> backgroundMode;  // --background transparent (or R,G,B: opaque)
  std::optional<int> samples;                    // --samples N
  std::vector<float> color;                      // --color R,G,B; empty: the file's or the scene's
  std::optional<CullMode> cull;
  bool twoSided = false;
  bool perspectiveCorrect = false;
  bool orthographic = false;  // --orthographic
  bool adaptive = false;      // --adaptive (METHODS.md §9)
  // The automatic camera: --view PRESET, then --azimuth/--elevation over it; --zoom; --up.
  std::string view;
  std::optional<float> azimuth, elevation, zoom;
  std::optional<UpAxis> up;
  float creaseAngle = 180.0f;
  size_t maxTriangles = LoadOptions{}.max_triangles;  // budget for the whole scene
  size_t maxFaceVertices = LoadOptions{}.max_face_vertices;
  // Where the loaders' warnings go (LoadOptions::warning); empty: stderr.
  std::function<void(const std::string&)> warning;
};

// Where a scene came from: a model (a file or a mesh) gets the automatic light, which
// turns with the view; a scene file's lights stay where the scene puts them.
enum class SceneSource { kModel, kSceneFile };

// The load options the overrides ask for (crease angle, limits, warnings).
LoadOptions LoadOptionsOf(const SceneOverrides& o);

// Applies every set field of `o` to `scene`. Throws UsageError for a setting that cannot
// work with this scene (a method its shading model lacks, a view option for a scene with
// its own camera, a bad specular name).
void ApplyOverrides(Scene& scene, const SceneOverrides& o, SceneSource source);

// Loads o.input (a .json scene file, a model file, or the built-in scene when empty) and
// applies the overrides.
Scene LoadSceneWithOverrides(const SceneOverrides& o);

}  // namespace fastshade
