// The tessellated Utah teapot and the built-in scene that shows it.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "fastshade/error.h"
#include "fastshade/io.h"

namespace fastshade {
namespace {

// 32 patches of segments^2 quads, two triangles each, less one triangle per quad along the
// collapsed edge (the lid tip and the base centre) of the 8 knob and bottom patches.
size_t ExpectedTriangles(int segments) { return 32u * segments * segments * 2u - 8u * segments; }

// Local bounds so the test does not depend on the rest of the library.
struct Box {
  Vec3 lo{1e30f, 1e30f, 1e30f};
  Vec3 hi{-1e30f, -1e30f, -1e30f};
};

Box BoundsOf(const Mesh& mesh) {
  Box box;
  for (const Vec3& p : mesh.positions) {
    box.lo = {std::min(box.lo.x, p.x), std::min(box.lo.y, p.y), std::min(box.lo.z, p.z)};
    box.hi = {std::max(box.hi.x, p.x), std::max(box.hi.y, p.y), std::max(box.hi.z, p.z)};
  }
  return box;
}

bool IsFinite(Vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

TEST(Teapot, TriangleCountFollowsSegments) {
  for (int segments : {1, 2, 4, 16}) {
    const Mesh mesh = BuildTeapotMesh(segments);
    EXPECT_EQ(mesh.TriangleCount(), ExpectedTriangles(segments)) << "segments " << segments;
    EXPECT_EQ(mesh.indices.size() % 3, 0u);
  }
  EXPECT_EQ(BuildTeapotMesh(16).TriangleCount(), 16256u);
}

TEST(Teapot, IndicesInRangeAndAttributesFinite) {
  const Mesh mesh = BuildTeapotMesh(16);
  ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
  // Seam welding shares the vertices of patch boundaries.
  EXPECT_LT(mesh.positions.size(), 32u * 17u * 17u);
  for (uint32_t index : mesh.indices) ASSERT_LT(index, mesh.positions.size());
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    ASSERT_TRUE(IsFinite(mesh.positions[i])) << "vertex " << i;
    ASSERT_TRUE(IsFinite(mesh.normals[i])) << "vertex " << i;
    ASSERT_NEAR(Length(mesh.normals[i]), 1.0f, 1e-4f) << "vertex " << i;
  }
}

TEST(Teapot, BoundsMatchNewellData) {
  const Box box = BoundsOf(BuildTeapotMesh(16));
  // Handle tip at x = -3 and the body's widest ring (radius 2) are patch corners, so
  // the tessellation reaches them exactly; the spout tip is inside a patch, near 3.43.
  EXPECT_NEAR(box.lo.x, -3.0f, 1e-4f);
  EXPECT_GT(box.hi.x, 3.40f);
  EXPECT_LT(box.hi.x, 3.45f);
  // z up in the data became y up: base on y = 0, lid knob at 3.15.
  EXPECT_NEAR(box.lo.y, 0.0f, 1e-5f);
  EXPECT_NEAR(box.hi.y, 3.15f, 1e-4f);
  EXPECT_NEAR(box.lo.z, -2.0f, 1e-4f);
  EXPECT_NEAR(box.hi.z, 2.0f, 1e-4f);
}

TEST(Teapot, BodyNormalsPointAwayFromAxis) {
  const Mesh mesh = BuildTeapotMesh(16);
  int checked = 0;
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    const Vec3 p = mesh.positions[i];
    const float radius = std::hypot(p.x, p.z);
    // The body wall only: above the base, below the rim's lip, outside the lid, and away
    // from the spout and handle, which stay within |z| < 0.7.
    if (p.y < 0.2f || p.y > 2.3f || radius < 1.45f || std::abs(p.z) < 0.8f) continue;
    const Vec3 radial{p.x / radius, 0.0f, p.z / radius};
    EXPECT_GT(Dot(mesh.normals[i], radial), 0.2f)
        << "vertex " << i << " at " << p.x << ", " << p.y << ", " << p.z;
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

TEST(Teapot, LidTopAndBaseCentreHaveAxisNormals) {
  const Mesh mesh = BuildTeapotMesh(16);
  int tips = 0, bases = 0;
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    const Vec3 p = mesh.positions[i];
    if (std::hypot(p.x, p.z) > 1e-4f) continue;
    if (std::abs(p.y - 3.15f) < 1e-4f) {
      EXPECT_GT(mesh.normals[i].y, 0.9999f);
      ++tips;
    } else if (std::abs(p.y) < 1e-4f) {
      EXPECT_LT(mesh.normals[i].y, -0.9999f);
      ++bases;
    }
  }
  // Welding merges each collapsed edge of the four knob and four bottom patches into one.
  EXPECT_EQ(tips, 1);
  EXPECT_EQ(bases, 1);
}

TEST(Teapot, TrianglesWindCounterClockwiseSeenFromOutside) {
  const Mesh mesh = BuildTeapotMesh(16);
  for (size_t t = 0; t < mesh.TriangleCount(); ++t) {
    const uint32_t a = mesh.indices[3 * t], b = mesh.indices[3 * t + 1],
                   c = mesh.indices[3 * t + 2];
    const Vec3 face =
        Cross(mesh.positions[b] - mesh.positions[a], mesh.positions[c] - mesh.positions[a]);
    ASSERT_GT(Length(face), 0.0f) << "zero-area triangle " << t;
    const Vec3 smooth = mesh.normals[a] + mesh.normals[b] + mesh.normals[c];
    ASSERT_GT(Dot(Normalize(face), Normalize(smooth)), 0.5f) << "triangle " << t;
  }
}

TEST(Teapot, OnlyTheModelsOpenEdgesAreUnshared) {
  for (int segments : {3, 16}) {
    const Mesh mesh = BuildTeapotMesh(segments);
    std::map<std::pair<uint32_t, uint32_t>, int> edge_uses;
    for (size_t t = 0; t < mesh.TriangleCount(); ++t) {
      for (int k = 0; k < 3; ++k) {
        const uint32_t a = mesh.indices[3 * t + k], b = mesh.indices[3 * t + (k + 1) % 3];
        ++edge_uses[{std::min(a, b), std::max(a, b)}];
      }
    }
    size_t open = 0;
    for (const auto& [edge, uses] : edge_uses) {
      EXPECT_LE(uses, 2);
      if (uses == 1) ++open;
    }
    // Newell's teapot is not closed: the lid's outer ring and the rim's inner ring
    // (4 patches each) and both ends of the handle and of the spout (2 patches each) are
    // open. Every other patch edge must be welded to its neighbour.
    EXPECT_EQ(open, 16u * segments) << "segments " << segments;
  }
}

TEST(Teapot, RejectsBadSegmentCounts) {
  EXPECT_THROW(BuildTeapotMesh(0), Error);
  EXPECT_THROW(BuildTeapotMesh(-3), Error);
  EXPECT_THROW(BuildTeapotMesh(257), Error);
  EXPECT_NO_THROW(BuildTeapotMesh(1));
}

TEST(BuiltinScene, TeapotOnGround) {
  const Scene scene = BuiltinScene();
  EXPECT_EQ(scene.width, 1280);
  EXPECT_EQ(scene.height, 720);
  ASSERT_EQ(scene.models.size(), 2u);
  EXPECT_EQ(scene.models[0].source, "builtin:teapot");
  EXPECT_EQ(scene.models[0].mesh.TriangleCount(), ExpectedTriangles(16));
  EXPECT_EQ(scene.models[1].source, "builtin:ground");
  ASSERT_TRUE(scene.camera.has_value());
  EXPECT_EQ(scene.shading.model, ShadingModel::kPhong);
  EXPECT_EQ(scene.shading.method, "exact");
  EXPECT_EQ(scene.cull, CullMode::kBack);
  ASSERT_FALSE(scene.lights.empty());
  for (const DirectionalLight& light : scene.lights) {
    EXPECT_NEAR(Length(light.direction), 1.0f, 1e-5f);
    EXPECT_GT(light.direction.y, 0.0f);
  }

  const Mesh& ground = scene.models[1].mesh;
  EXPECT_GE(ground.TriangleCount(), 64u);
  ASSERT_EQ(ground.normals.size(), ground.positions.size());
  for (size_t i = 0; i < ground.positions.size(); ++i) {
    EXPECT_EQ(ground.positions[i].y, 0.0f);
    EXPECT_EQ(ground.normals[i].y, 1.0f);
  }
  for (size_t t = 0; t < ground.TriangleCount(); ++t) {
    const Vec3 a = ground.positions[ground.indices[3 * t]];
    const Vec3 b = ground.positions[ground.indices[3 * t + 1]];
    const Vec3 c = ground.positions[ground.indices[3 * t + 2]];
    EXPECT_GT(Cross(b - a, c - a).y, 0.0f) << "ground triangle " << t << " faces down";
  }
  // The camera is above the ground, in front of the teapot, and looks down at it.
  EXPECT_GT(scene.camera->eye.y, scene.camera->target.y);
  EXPECT_GT(scene.camera->eye.z, 2.0f);
}

}  // namespace
}  // namespace fastshade
