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

// worldFromObject = translate * Rz * Ry * Rx * scale (scale per axis: a non-uniform scale
// squashes the model and its normals follow by the inverse transpose), or `matrix` as it is
// (row by row, applied to column vectors) where it is set. A mirroring transform (negative
// determinant) keeps the faces' fronts: the renderer reverses the corners' order.
struct Transform {
  Vec3 scale{1, 1, 1};
  Vec3 rotate_deg{0, 0, 0};
  Vec3 translate{0, 0, 0};
  std::optional<Mat4> matrix;
  Mat4 WorldFromObject() const;
};

struct Model {
  Mesh mesh;
  Transform transform;
  Material material;
  std::string source;  // file it came from, for messages
};

// The axis of the models' coordinates that points up in the picture. The models are turned
// so that it lies along +Y, the world's up, in which the camera and the lights are given;
// the turn is a signed permutation of the axes, so positions move exactly.
enum class UpAxis { kPosX, kNegX, kPosY, kNegY, kPosZ, kNegZ };

// Where the automatic camera stands (used only when the scene has no camera), around the
// centre of the models' bounding sphere in the world after the up turn: azimuth around
// the up axis from the front (+Z) toward the right (+X), elevation above the horizontal.
struct AutoView {
  float azimuth_deg = 35;
  float elevation_deg = 25;  // [-90, 90]
  float zoom = 1;            // (0, kMaxZoom]: the distance that frames the sphere, divided by it
};
inline constexpr float kMaxZoom = 1000;

// Named views (fastshade --view, the scene's "view": {"preset"}): front (azimuth 0,
// elevation 0), back (180, 0), left (-90, 0), right (90, 0), top (0, 90), bottom
// (0, -90), iso (45, 35.26: the cube's diagonal toward the eye) and three-quarter
// (35, 25, the default).
std::optional<AutoView> ParseViewPreset(const std::string& name);
const char* const* ViewPresetNames();  // null-terminated
std::optional<UpAxis> ParseUpAxis(const std::string& name);  // "+X", "-X", ..., "+Z", "-Z" (also "X", "y", ...)
const char* ToString(UpAxis up);

// How the camera projects: perspective (the camera's fov_y), or orthographic, parallel
// rays showing the box whose height is what the perspective view shows at the target,
// 2 * |eye - target| * tan(fov_y / 2), so that the automatic camera frames the models and
// zoom works alike in both.
enum class Projection { kPerspective, kOrthographic };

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

// What lies behind the models: the background colour, or nothing (the image gets an alpha
// plane, each pixel's alpha the share of its samples that a triangle covers).
enum class BackgroundMode { kOpaque, kTransparent };

// Samples per pixel that Scene::samples accepts (the patterns of raster/samples.h).
inline constexpr int kSampleCounts[] = {1, 2, 4, 8, 16};

// The sample count a frame of `scene` uses: its own, else 1.
struct Scene;
int FrameSamples(const Scene& scene);

struct Scene {
  int width = 1280;
  int height = 720;
  Vec3 background{0.05f, 0.05f, 0.08f};
  BackgroundMode background_mode = BackgroundMode::kOpaque;
  // Anti-aliasing by supersampling: each pixel is the average of this many samples (one of
  // kSampleCounts) on the Direct3D standard patterns, each rasterized and shaded as a pixel
  // of a one-sample frame is, so a frame costs about `samples` one-sample frames less the
  // vertex stage, which runs once. Empty: the caller's default (Render: 1; `fastshade
  // render`: 4).
  std::optional<int> samples;
  std::optional<Camera> camera;  // empty: the automatic camera, placed by `view`
  AutoView view;
  Projection projection = Projection::kPerspective;
  UpAxis up = UpAxis::kPosY;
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

// The automatic camera: it looks at the centre of the bounding sphere of all models in
// world space from scene.view's direction, at the distance that frames the sphere
// (divided by the zoom).
Camera AutoCamera(const Scene& scene);
// A world direction turned with the automatic camera from view `from` to view `to`: the
// same direction in the new camera's frame (right, up, toward the eye) as it had in the
// old one's. The automatic light of a model file follows the view this way, so that a
// model seen from behind or below is lit as it is from the front.
Vec3 TurnWithView(Vec3 direction, const AutoView& from, const AutoView& to);
// worldFromObject of a model in the scene: the scene's up turn after the model's transform.
Mat4 WorldFromModel(const Scene& scene, const Model& model);

}  // namespace fastshade
