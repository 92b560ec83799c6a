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
  return Mat4::Translate(translate) * Mat4::RotateZ(rotate_deg.z) * Mat4::RotateY(rotate_deg.y) *
         Mat4::RotateX(rotate_deg.x) * Mat4::Scale({scale, scale, scale});
}

namespace {

// f(block, lo, hi) for the fixed blocks [lo, hi) of kBoundsBlock positions of [0, n), in
// parallel; the blocks, not the threads, decide what is combined, so results merged in
// block order are the same at any thread count.
constexpr size_t kBoundsBlock = 65536;
template <class F>
void ForPositionBlocks(size_t n, const F& f) {
  parallel::For(size_t{0}, (n + kBoundsBlock - 1) / kBoundsBlock, [&](size_t b) {
    f(b, b * kBoundsBlock, std::min(n, (b + 1) * kBoundsBlock));
  });
}

}  // namespace

Vec3 AutoViewDirection() {
  constexpr float kAzimuth = 35.0f * std::numbers::pi_v<float> / 180.0f;
  constexpr float kElevation = 25.0f * std::numbers::pi_v<float> / 180.0f;
  return {std::cos(kElevation) * std::sin(kAzimuth), std::sin(kElevation),
          std::cos(kElevation) * std::cos(kAzimuth)};
}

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
    const Mat4 worldFromObject = model.transform.WorldFromObject();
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
    const Mat4 worldFromObject = model.transform.WorldFromObject();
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
  const float distance = 1.05f * radius / std::sin(std::min(halfFovY, halfFovX));
  const Vec3 toEye = AutoViewDirection();
  camera.target = centre;
  camera.eye = centre + toEye * distance;
  camera.up = {0, 1, 0};
  camera.near = std::max(distance - radius * 1.5f, distance * 1e-3f);
  camera.far = distance + radius * 1.5f;
  return camera;
}

FrameCamera ComputeFrameCamera(const Scene& scene) {
  FrameCamera frame;
  frame.camera = scene.camera ? *scene.camera : AutoCamera(scene);
  const Camera& c = frame.camera;
  frame.viewFromWorld = Mat4::LookAt(c.eye, c.target, c.up);
  frame.clipFromView =
      Mat4::Perspective(c.fov_y, float(scene.width) / float(std::max(scene.height, 1)), c.near, c.far);
  frame.toViewer = Normalize(c.eye - c.target);
  return frame;
}

}  // namespace fastshade
