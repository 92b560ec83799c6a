#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "fastshade/mesh.h"
#include "fastshade/scene.h"

namespace fastshade {

struct LoadOptions {
  // Used when the file has no normals; see ComputeSmoothNormals.
  float crease_angle_deg = 180.0f;
  // Refuse a model with more triangles than this (a resource budget, not a format limit).
  size_t max_triangles = 50'000'000;
  // Refuse a PLY or OBJ face with more corners than this: assimp triangulates a polygon in time
  // quadratic in its corners, so a face of 100k corners would stall the load for
  // seconds; this bounds the cost per corner (docs/ROBUSTNESS.md, Limits).
  size_t max_face_vertices = 1024;
  // Called with "PATH: problem", one line, for what the loader skips instead of refusing
  // the model (a material it cannot read: the mesh is still drawn). When empty, the line
  // goes to stderr as "fastshade: warning: PATH: problem".
  std::function<void(const std::string& message)> warning;
};

// Loads a model file: OBJ, PLY, STL and glTF 2.0 (.gltf/.glb) with fastshade's own
// readers (assimp for what they hand on), every other format the installed assimp
// imports (FBX, Collada, 3DS, ...; ModelFormats lists them) through assimp. All meshes
// of the file are merged into one with their node transforms applied. Throws Error
// ("PATH: problem") on a missing, unknown, malformed or empty file.
Mesh LoadModel(const std::string& path, const LoadOptions& options = {});

// An extension LoadModel takes (lower case, with the dot) and which reader takes it.
struct ModelFormat {
  enum class Reader {
    kOwn,     // fastshade's own reader (it may hand a file it does not read to assimp)
    kAssimp,  // the assimp import
  };
  std::string extension;
  Reader reader;
};
// Every extension LoadModel takes: the own readers' first, then assimp's, sorted.
std::vector<ModelFormat> ModelFormats();
// The version of the assimp library the formats come from, as "MAJOR.MINOR.PATCH".
std::string AssimpVersion();

// Parses a scene file (docs/scene-format.md) and loads its models; paths are relative to
// the scene file. Unknown keys and wrong types are errors naming the key.
Scene LoadScene(const std::string& path, const LoadOptions& options = {});
// The same from text; model paths are relative to baseDir; `source` names it in messages.
Scene ParseScene(const std::string& jsonText, const std::string& baseDir,
                 const std::string& source, const LoadOptions& options = {});

// A loaded mesh into the scene's models, with `transform`: with `material` (the scene
// names one), one model of that material and no vertex colours; else one model per material of the file
// (SplitByMaterial), or one of the default material where the file names none.
void AddModel(Scene& scene, Mesh mesh, const Transform& transform, const std::optional<Material>& material,
              const std::string& source);

// A scene with one model from a file (one per material of the file), the automatic camera and the default light. A mesh
// that turns its faces away from the automatic view (less than a quarter of its projected
// area front-facing: an open mesh seen from behind) gets both sides drawn and lit (cull
// none, two_sided), so that it is not culled to an empty picture.
Scene SceneFromModel(const std::string& path, const LoadOptions& options = {});
// The same for a mesh already in memory (the Python module's numpy arrays), validated first;
// `source` names it in messages.
Scene SceneFromMesh(Mesh mesh, const std::string& source);

// The Utah teapot, tessellated from its 32 public-domain Bezier patches with `segments`
// steps per patch side, with analytic normals. Object space: z up as in the original
// data is turned to y up, base on y = 0, about 3 units tall (the original scale).
Mesh BuildTeapotMesh(int segments = 16);

// The built-in scene of `fastshade render` with no arguments: the teapot on a ground
// plane, lit by a key light, 1280x720, exact Phong.
Scene BuiltinScene();

}  // namespace fastshade
