// Cameras: the scene's own, or the automatic three-quarter view that frames the models.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <vector>

#include "fastshade/render.h"
#include "fastshade/scene.h"
#include "geometry/auto_view.h"
#include "util/parallel.h"

namespace fastshade {

Mat4 Transform::WorldFromObject() const {
  if (matrix) return *matrix;
  return Mat4::Translate(translate) * Mat4::RotateZ(rotate_deg.z) * Mat4::RotateY(rotate_deg.y) *
         Mat4::RotateX(rotate_deg.x) * Mat4::Scale(scale);
}

namespace {

// f(block, lo, hi) for the fixed blocks [lo, hi) of kBoundsBlock positions of [0, n), in
// parallel; the blocks, not the threads, decide what is combined, so results merged in
// block order are the same at any thread count.
constexpr size_t kBoundsBlock = 65536;
template <class F>
void ForPositionBlocks(size_t n, const F& f) {
  parallel::For(size_t{0}, (n + kBoundsBlock - 1) / kBoundsBlock,
                [&](size_t b) { f(b, b * kBoundsBlock, std::min(n, (b + 1) * kBoundsBlock)); });
}

// Row r of the turn holds the object axis (with its sign) that becomes world axis r
// (Mat4 is column-major: m[column][row]).
Mat4 UpTurn(UpAxis up) {
  Mat4 m;
  auto rows = [&m](Vec3 x, Vec3 y, Vec3 z) {
    const Vec3 r[3] = {x, y, z};
    for (int row = 0; row < 3; ++row)
      for (int column = 0; column < 3; ++column) m.m[column][row] = r[row][column];
  };
  switch (up) {
    case UpAxis::kPosY:
      break;
    case UpAxis::kNegY:
      rows({1, 0, 0}, {0, -1, 0}, {0, 0, -1});
      break;
    case UpAxis::kPosZ:
      rows({1, 0, 0}, {0, 0, 1}, {0, -1, 0});
      break;  // the front (-Y) faces +Z
    case UpAxis::kNegZ:
      rows({1, 0, 0}, {0, 0, -1}, {0, 1, 0});
      break;
    case UpAxis::kPosX:
      rows({0, -1, 0}, {1, 0, 0}, {0, 0, 1});
      break;
    case UpAxis::kNegX:
      rows({0, 1, 0}, {-1, 0, 0}, {0, 0, 1});
      break;
  }
  return m;
}

struct NamedView {
  const char* name;
  AutoView view;
};
constexpr NamedView kViews[] = {
    {"front", {0, 0}}, {"back", {180, 0}},   {"left", {-90, 0}},       {"right", {90, 0}},
    {"top", {0, 90}},  {"bottom", {0, -90}}, {"iso", {45, 35.26439f}}, {"three-quarter", {}},
};
constexpr const char* kViewNames[] = {"front",  "back", "left",          "right", "top",
                                      "bottom", "iso",  "three-quarter", nullptr};
static_assert(std::size(kViewNames) == std::size(kViews) + 1);

constexpr const char* kUpNames[] = {"+X", "-X", "+Y", "-Y", "+Z", "-Z"};

}  // namespace

std::optional<AutoView> ParseViewPreset(const std::string& name) {
  for (const NamedView& v : kViews)
    if (name == v.name) return v.view;
  return std::nullopt;
}

const char* const* ViewPresetNames() { return kViewNames; }

std::optional<UpAxis> ParseUpAxis(const std::string& name) {
  std::string n = name;
  if (n.size() == 1) n = "+" + n;
  if (n.size() != 2) return std::nullopt;
  n[1] = char(std::toupper(static_cast<unsigned char>(n[1])));
  for (int i = 0; i < 6; ++i)
    if (n == kUpNames[i]) return UpAxis(i);
  return std::nullopt;
}

const char* ToString(UpAxis up) { return kUpNames[int(up)]; }

namespace {

// The automatic camera's frame for a view, as the columns right, up, toward the eye
// (the frame LookAt builds from the eye direction and world up, away from the poles).
struct ViewFrame {
  Vec3 right, up, toEye;
};
ViewFrame FrameOf(const AutoView& view) {
  const float azimuth = view.azimuth_deg * std::numbers::pi_v<float> / 180.0f;
  const float elevation = view.elevation_deg * std::numbers::pi_v<float> / 180.0f;
  ViewFrame f;
  f.toEye = {std::cos(elevation) * std::sin(azimuth), std::sin(elevation), std::cos(elevation) * std::cos(azimuth)};
  f.right = {std::cos(azimuth), 0, -std::sin(azimuth)};
  f.up = Cross(f.toEye, f.right);
  return f;
}

}  // namespace

Vec3 TurnWithView(Vec3 direction, const AutoView& from, const AutoView& to) {
  if (from.azimuth_deg == to.azimuth_deg && from.elevation_deg == to.elevation_deg) return direction;
  const ViewFrame a = FrameOf(from), b = FrameOf(to);
  const Vec3 inView{Dot(direction, a.right), Dot(direction, a.up), Dot(direction, a.toEye)};
  return b.right * inView.x + b.up * inView.y + b.toEye * inView.z;
}

Mat4 WorldFromModel(const Scene& scene, const Model& model) {
  // The +Y turn is skipped rather than multiplied: 1 * x + 0 * y + ... is x but turns a
  // -0 into +0, and the models of every scene without `up` keep their exact matrices.
  if (scene.up == UpAxis::kPosY) return model.transform.WorldFromObject();
  return UpTurn(scene.up) * model.transform.WorldFromObject();
}

Vec3 AutoViewDirection(const AutoView& view) { return FrameOf(view).toEye; }

FacingAreas ProjectedAreas(const Mesh& mesh, Vec3 toEye) {
  const std::vector<Vec3>& p = mesh.positions;
  const std::vector<uint32_t>& idx = mesh.indices;
  const size_t triangles = idx.size() / 3;
  std::vector<FacingAreas> blocks((triangles + kBoundsBlock - 1) / kBoundsBlock);
  ForPositionBlocks(triangles, [&](size_t b, size_t lo, size_t hi) {
    FacingAreas sum;
    for (size_t t = lo; t < hi; ++t) {
      const uint32_t i0 = idx[3 * t], i1 = idx[3 * t + 1], i2 = idx[3 * t + 2];
      if (i0 >= p.size() || i1 >= p.size() || i2 >= p.size()) continue;  // ValidateMesh refuses it
      const double area = Dot(Cross(p[i1] - p[i0], p[i2] - p[i0]), toEye);
      if (area > 0) sum.front += area;
      if (area < 0) sum.back -= area;
    }
    blocks[b] = sum;
  });
  FacingAreas total;
  for (const FacingAreas& block : blocks) total.front += block.front, total.back += block.back;
  return total;
}

void DrawSidesForAutoView(Scene& scene) {
  if (scene.models.size() != 1) return;
  const Model& model = scene.models[0];
  // The view direction in the model's frame: the world-from-object matrix of a model file
  // is the up turn, a rotation, so its transpose takes world directions back.
  const Mat4 worldFromObject = WorldFromModel(scene, model);
  const Vec3 toEye = AutoViewDirection(scene.view);
  Vec3 objectToEye;
  for (int i = 0; i < 3; ++i)
    objectToEye[i] =
        worldFromObject.m[i][0] * toEye.x + worldFromObject.m[i][1] * toEye.y + worldFromObject.m[i][2] * toEye.z;
  const FacingAreas areas = ProjectedAreas(model.mesh, objectToEye);
  const bool bothSides = areas.back > 3.0 * areas.front;
  scene.cull = bothSides ? CullMode::kNone : CullMode::kBack;
  scene.two_sided = bothSides;
}

Camera AutoCamera(const Scene& scene) {
  // Bounding sphere of all models in world space: centre of the world-space box, radius
  // the largest distance of a vertex from it (tight enough to frame, cheap to compute).
  // Both passes run over blocks of positions in parallel (a 1M-triangle STL with facet
  // normals has 3M, too many for one thread in a one-shot render), each block's box or
  // radius merged in order. A model without a transform (every model file rendered on its
  // own) skips the matrix: the identity's TransformPoint(p) is p + 0 bit for bit (1 * x
  // is x, the products with 0 are zeros, and the last term added is +0, which only turns
  // -0 into +0), so the box and the radius are the same bits without the 4x4 product.
  auto isIdentity = [](const Mat4& m) {
    const Mat4 identity = Mat4::Identity();
    return std::memcmp(&m, &identity, sizeof m) == 0;
  };
  Bounds box;
  for (const Model& model : scene.models) {
    const Mat4 worldFromObject = WorldFromModel(scene, model);
    const bool identity = isIdentity(worldFromObject);
    const std::vector<Vec3>& positions = model.mesh.positions;
    std::vector<Bounds> blocks((positions.size() + kBoundsBlock - 1) / kBoundsBlock);
    ForPositionBlocks(positions.size(), [&](size_t b, size_t lo, size_t hi) {
      Bounds& block = blocks[b];
      if (identity) {
        for (size_t i = lo; i < hi; ++i) block.Extend(positions[i] + Vec3(0, 0, 0));
      } else {
        for (size_t i = lo; i < hi; ++i) block.Extend(worldFromObject.TransformPoint(positions[i]));
      }
    });
    for (const Bounds& block : blocks) {
      if (!block.Empty()) box.Extend(block.lo), box.Extend(block.hi);
    }
  }
  Camera camera;
  if (box.Empty()) return camera;
  const Vec3 centre = (box.lo + box.hi) * 0.5f;
  float radius2 = 0;
  for (const Model& model : scene.models) {
    const Mat4 worldFromObject = WorldFromModel(scene, model);
    const bool identity = isIdentity(worldFromObject);
    const std::vector<Vec3>& positions = model.mesh.positions;
    std::vector<float> blocks((positions.size() + kBoundsBlock - 1) / kBoundsBlock, 0.0f);
    ForPositionBlocks(positions.size(), [&](size_t b, size_t lo, size_t hi) {
      float r2 = 0;
      for (size_t i = lo; i < hi; ++i) {
        // (p + 0) - centre and p - centre differ at most in the sign of a zero.
        const Vec3 d = (identity ? positions[i] : worldFromObject.TransformPoint(positions[i])) - centre;
        r2 = std::max(r2, Dot(d, d));
      }
      blocks[b] = r2;
    });
    for (const float r2 : blocks) radius2 = std::max(radius2, r2);
  }
  const float radius = std::max(std::sqrt(radius2), 1e-6f);
  // Distance at which the sphere fits the narrower of the two fields of view, with 5% margin.
  const float aspect = float(scene.width) / float(std::max(scene.height, 1));
  const float halfFovY = camera.fov_y * 0.5f * std::numbers::pi_v<float> / 180.0f;
  const float halfFovX = std::atan(std::tan(halfFovY) * aspect);
  const float distance = 1.05f * radius / std::sin(std::min(halfFovY, halfFovX)) / scene.view.zoom;
  const float azimuth = scene.view.azimuth_deg * std::numbers::pi_v<float> / 180.0f;
  const float elevation = scene.view.elevation_deg * std::numbers::pi_v<float> / 180.0f;
  const Vec3 toEye{std::cos(elevation) * std::sin(azimuth), std::sin(elevation),
                   std::cos(elevation) * std::cos(azimuth)};
  camera.target = centre;
  camera.eye = centre + toEye * distance;
  // World up, except near the poles where it would be (nearly) the view direction: there
  // the tangent of the meridian, d(toEye)/d(elevation), which is perpendicular to it at
  // every elevation (LookAt makes the same frame from either where both are usable).
  camera.up = std::abs(scene.view.elevation_deg) <= 60.0f
                  ? Vec3{0, 1, 0}
                  : Vec3{-std::sin(elevation) * std::sin(azimuth), std::cos(elevation),
                         -std::sin(elevation) * std::cos(azimuth)};
  camera.near = std::max(distance - radius * 1.5f, distance * 1e-3f);
  camera.far = distance + radius * 1.5f;
  return camera;
}

FrameCamera ComputeFrameCamera(const Scene& scene) {
  FrameCamera frame;
  frame.camera = scene.camera ? *scene.camera : AutoCamera(scene);
  const Camera& c = frame.camera;
  frame.viewFromWorld = Mat4::LookAt(c.eye, c.target, c.up);
  const float aspect = float(scene.width) / float(std::max(scene.height, 1));
  if (scene.projection == Projection::kOrthographic) {
    const Vec3 d = c.eye - c.target;
    const float halfHeight = std::sqrt(Dot(d, d)) * std::tan(c.fov_y * 0.5f * std::numbers::pi_v<float> / 180.0f);
    frame.clipFromView = Mat4::Orthographic(halfHeight * aspect, halfHeight, c.near, c.far);
  } else {
    frame.clipFromView = Mat4::Perspective(c.fov_y, aspect, c.near, c.far);
  }
  frame.toViewer = Normalize(c.eye - c.target);
  return frame;
}

}  // namespace fastshade
