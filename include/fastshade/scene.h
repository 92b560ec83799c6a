#pragma once

#include <optional>
#include <string>
#include <vector>

#include "fastshade/math.h"
#include "fastshade/mesh.h"

namespace fastshade {

struct Camera {
  Vec3 eye{0, 0.5f, 3};
  Vec3 target{0, 0, 0};
  Vec3 up{0, 1, 0};
  float fov_y = 40;  // degrees, vertical
  float near = 0.05f;
  float far = 100;
};

// Directional light: `direction` points from the surface toward the light (L), world space.
struct DirectionalLight {
  Vec3 direction{0.3f, 0.6f, 1.0f};
  Vec3 color{1, 1, 1};
};

struct Material {
  Vec3 ambient{0.8f, 0.6f, 0.5f};
  Vec3 diffuse{0.8f, 0.6f, 0.5f};
  Vec3 specular{0.5f, 0.5f, 0.5f};
  float shininess = 64;
};

// worldFromObject = translate * Rz * Ry * Rx * scale.
struct Transform {
  float scale = 1;
  Vec3 rotate_deg{0, 0, 0};
  Vec3 translate{0, 0, 0};
  Mat4 WorldFromObject() const;
};

struct Model {
  Mesh mesh;
  Transform transform;
  Material material;
  std::string source;  // file it came from, for messages
};

enum class ShadingModel { kFlat, kGouraud, kPhong };
enum class CullMode { kBack, kNone };

struct ShadingOptions {
  ShadingModel model = ShadingModel::kPhong;
  // Method of the shading model (METHODS.md). Empty picks the model's default, the first
  // entry of SupportedMethods(model).
  std::string method;
  bool perspective_correct = false;
  // Adaptive shading (METHODS.md §9, docs/HIGHLIGHTS.md), with every model and method: the
  // triangles (gouraud: the vertices) on which no specular term can reach half an 8-bit
  // level get the diffuse-only model. The image moves by at most one level.
  bool adaptive = false;
  // Max intensity error, in (0, 1], that an accelerated Phong method (adaptive-normalize,
  // slerp, hybrid) may add to a pixel against `exact` (docs/PHONG.md); the specular
  // evaluator's own error (specular_tolerance) comes on top.
  float tolerance = 1.0f / 255.0f;
  // Evaluator of the specular power max(0, N.H)^n (docs/SPECULAR.md): "exact", "cosk",
  // "schlick", "schlick-k", "poly2", "poly3", "lyon", optionally with its parameter
  // ("cosk:3", "lyon:7"), or "auto". Empty: exact pow for Phong's "exact" method and for
  // flat and Gouraud, auto for Phong's accelerated methods.
  std::string specular;
  // Max absolute error of the specular power that auto (and a name without a parameter)
  // may choose, in (0, 1].
  float specular_tolerance = 1.0f / 255.0f;
};

struct Scene {
  int width = 1280;
  int height = 720;
  Vec3 background{0.05f, 0.05f, 0.08f};
  std::optional<Camera> camera;  // empty: automatic three-quarter view of the models
  Vec3 ambient{0.1f, 0.1f, 0.1f};
  std::vector<DirectionalLight> lights{DirectionalLight{}};
  std::vector<Model> models;
  ShadingOptions shading;
  CullMode cull = CullMode::kBack;
  bool two_sided = false;
};

const char* ToString(ShadingModel model);
std::optional<ShadingModel> ParseShadingModel(const std::string& name);
// Methods each shading model accepts; the first is the default.
std::vector<std::string> SupportedMethods(ShadingModel model);

// The automatic camera: a three-quarter view (azimuth 35 degrees, elevation 25 degrees
// above the +z side) that frames the bounding sphere of all models in world space.
Camera AutoCamera(const Scene& scene);

}  // namespace fastshade
