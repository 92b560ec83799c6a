// LoadModel on every supported format, ComputeSmoothNormals, ValidateMesh, and the error
// for each kind of bad file. Data: tests/data/models and tests/data/bad, written by
// tests/data/models/make_models.py.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <hwy/highway.h>
#include <hwy/targets.h>
#include <hwy/tests/hwy_gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <unordered_map>
#include <vector>

#include "fastshade/error.h"
#include "fastshade/io.h"
#include "fastshade/mesh.h"
#include "geometry/face_geometry.h"
#include "geometry/weld.h"
#include "io/model_reader.h"
#include "reader_compare.h"

namespace fastshade {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

std::string Model(const std::string& name) {
  return std::string(FASTSHADE_TEST_DATA) + "/models/" + name;
}
std::string Bad(const std::string& name) {
  return std::string(FASTSHADE_TEST_DATA) + "/bad/" + name;
}

constexpr float kEps = 1e-5f;

void ExpectVec(Vec3 actual, Vec3 expected, float eps = kEps) {
  EXPECT_NEAR(actual.x, expected.x, eps);
  EXPECT_NEAR(actual.y, expected.y, eps);
  EXPECT_NEAR(actual.z, expected.z, eps);
}

void ExpectBounds(const Bounds& b, Vec3 lo, Vec3 hi) {
  ASSERT_FALSE(b.Empty());
  ExpectVec(b.lo, lo);
  ExpectVec(b.hi, hi);
}

void ExpectUnitNormals(const Mesh& mesh) {
  ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
  for (size_t i = 0; i < mesh.normals.size(); ++i) {
    EXPECT_NEAR(Length(mesh.normals[i]), 1.0f, 1e-5f) << "vertex " << i;
  }
}

// Geometric (winding) normal of triangle t, unnormalized.
Vec3 FaceNormal(const Mesh& mesh, size_t t) {
  const Vec3 a = mesh.positions[mesh.indices[3 * t]];
  const Vec3 b = mesh.positions[mesh.indices[3 * t + 1]];
  const Vec3 c = mesh.positions[mesh.indices[3 * t + 2]];
  return Cross(b - a, c - a);
}

// Each normal is a unit axis vector equal to the faces' direction (flat cube shading).
void ExpectFlatCubeNormals(const Mesh& mesh) {
  for (size_t t = 0; t < mesh.TriangleCount(); ++t) {
    const Vec3 face = Normalize(FaceNormal(mesh, t));
    for (int k = 0; k < 3; ++k) ExpectVec(mesh.normals[mesh.indices[3 * t + k]], face);
  }
}

// Every normal points along its vertex's position from the center (cube corner
// diagonals for a cube centered at `center`).
void ExpectRadialNormals(const Mesh& mesh, Vec3 center = {}) {
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    ExpectVec(mesh.normals[i], Normalize(mesh.positions[i] - center));
  }
}

// Triangles face outward: winding normal agrees with the vertex normals.
void ExpectWindingMatchesNormals(const Mesh& mesh) {
  for (size_t t = 0; t < mesh.TriangleCount(); ++t) {
    const Vec3 face = FaceNormal(mesh, t);
    for (int k = 0; k < 3; ++k) {
      EXPECT_GT(Dot(face, mesh.normals[mesh.indices[3 * t + k]]), 0.0f) << "triangle " << t;
    }
  }
}

// The unit cube [-0.5, 0.5]^3: 8 shared vertices, 12 triangles, outward winding.
Mesh CubeMesh() {
  Mesh m;
  for (int i = 0; i < 8; ++i) {
    m.positions.emplace_back((i & 1) ? 0.5f : -0.5f, (i & 2) ? 0.5f : -0.5f,
                             (i & 4) ? 0.5f : -0.5f);
  }
  const uint32_t quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.indices.insert(m.indices.end(), {q[0], q[1], q[2], q[0], q[2], q[3]});
  }
  return m;
}

// --- good files ---------------------------------------------------------------------

TEST(LoadModel, ObjCubeKeepsFileNormals) {
  const Mesh m = LoadModel(Model("cube.obj"));
  EXPECT_EQ(m.TriangleCount(), 12u);   // 6 quads, triangulated
  EXPECT_EQ(m.positions.size(), 24u);  // a corner per face normal
  ExpectBounds(ComputeBounds(m), {-0.5f, -0.5f, -0.5f}, {0.5f, 0.5f, 0.5f});
  ExpectUnitNormals(m);
  ExpectFlatCubeNormals(m);
}

TEST(LoadModel, ObjWithoutNormalsGetsSmoothNormals) {
  const Mesh m = LoadModel(Model("tetra_nonormals.obj"));
  EXPECT_EQ(m.TriangleCount(), 4u);
  EXPECT_EQ(m.positions.size(), 4u);
  ExpectBounds(ComputeBounds(m), {0, 0, 0}, {1, 1, 1});
  ExpectUnitNormals(m);
  ExpectWindingMatchesNormals(m);
  for (size_t i = 0; i < m.positions.size(); ++i) {
    // The origin corner sees three right angles of the -x, -y, -z faces.
    if (Length(m.positions[i]) == 0.0f) ExpectVec(m.normals[i], Normalize(Vec3(-1, -1, -1)));
  }
}

TEST(LoadModel, CreaseAngleOptionSplitsSharpEdges) {
  LoadOptions options;
  options.crease_angle_deg = 30;
  const Mesh m = LoadModel(Model("tetra_nonormals.obj"), options);
  EXPECT_EQ(m.TriangleCount(), 4u);
  EXPECT_EQ(m.positions.size(), 12u);  // every corner of the tetrahedron is sharp
  ExpectUnitNormals(m);
  for (size_t t = 0; t < m.TriangleCount(); ++t) {
    for (int k = 0; k < 3; ++k) {
      ExpectVec(m.normals[m.indices[3 * t + k]], Normalize(FaceNormal(m, t)));
    }
  }
}

TEST(LoadModel, ObjMultipleObjectsAreMerged) {
  const Mesh m = LoadModel(Model("multi_group.obj"));
  EXPECT_EQ(m.TriangleCount(), 6u);  // quad (2) + tetrahedron (4)
  ExpectBounds(ComputeBounds(m), {0, 0, 0}, {4, 1, 1});
  ExpectUnitNormals(m);
  ExpectWindingMatchesNormals(m);
}

TEST(LoadModel, PointsAndLinesAreSkipped) {
  const Mesh m = LoadModel(Model("mixed_primitives.obj"));
  EXPECT_EQ(m.TriangleCount(), 4u);  // the tetrahedron; its "l" and "p" lines are dropped
  ExpectBounds(ComputeBounds(m), {0, 0, 0}, {1, 1, 1});
  ExpectUnitNormals(m);
}

TEST(LoadModel, PlyAsciiWithoutNormals) {
  const Mesh m = LoadModel(Model("cube_ascii.ply"));
  EXPECT_EQ(m.TriangleCount(), 12u);
  EXPECT_EQ(m.positions.size(), 8u);
  ExpectBounds(ComputeBounds(m), {-0.5f, -0.5f, -0.5f}, {0.5f, 0.5f, 0.5f});
  ExpectUnitNormals(m);
  ExpectRadialNormals(m);
}

TEST(LoadModel, PlyBinaryWithNormals) {
  const Mesh m = LoadModel(Model("cube_binary.ply"));
  EXPECT_EQ(m.TriangleCount(), 12u);
  EXPECT_EQ(m.positions.size(), 8u);
  ExpectBounds(ComputeBounds(m), {-0.5f, -0.5f, -0.5f}, {0.5f, 0.5f, 0.5f});
  ExpectUnitNormals(m);
  ExpectRadialNormals(m);  // the file's normals are the corner diagonals
}

TEST(LoadModel, StlAsciiKeepsFacetNormals) {
  const Mesh m = LoadModel(Model("cube_ascii.stl"));
  EXPECT_EQ(m.TriangleCount(), 12u);
  EXPECT_EQ(m.positions.size(), 24u);
  ExpectBounds(ComputeBounds(m), {-0.5f, -0.5f, -0.5f}, {0.5f, 0.5f, 0.5f});
  ExpectUnitNormals(m);
  ExpectFlatCubeNormals(m);
}

TEST(LoadModel, StlBinaryWithZeroNormalsGetsComputedNormals) {
  const Mesh m = LoadModel(Model("cube_binary.stl"));
  EXPECT_EQ(m.TriangleCount(), 12u);
  EXPECT_EQ(m.positions.size(), 8u);  // STL corners are welded
  ExpectBounds(ComputeBounds(m), {-0.5f, -0.5f, -0.5f}, {0.5f, 0.5f, 0.5f});
  ExpectUnitNormals(m);
  ExpectRadialNormals(m);
}

// scene.gltf/.glb: node "parent" (translate (0,1,0), scale 2) holds a unit cube and has a
// child (translate (3,0,0)) with the same cube, so the child lands at x in [5, 7].
void ExpectGltfScene(const Mesh& m) {
  EXPECT_EQ(m.TriangleCount(), 24u);
  ExpectBounds(ComputeBounds(m), {-1, 0, -1}, {7, 2, 1});
  Bounds child, parent;
  for (const Vec3& p : m.positions) (p.x > 3 ? child : parent).Extend(p);
  ExpectBounds(child, {5, 0, -1}, {7, 2, 1});
  ExpectBounds(parent, {-1, 0, -1}, {1, 2, 1});
  ExpectUnitNormals(m);
  ExpectWindingMatchesNormals(m);
}

TEST(LoadModel, GltfEmbeddedBufferAppliesNodeTransforms) {
  const Mesh m = LoadModel(Model("scene.gltf"));
  ExpectGltfScene(m);
  EXPECT_EQ(m.positions.size(), 48u);
  ExpectFlatCubeNormals(m);  // file normals, carried through the scale
}

TEST(LoadModel, GltfExternalBuffer) {
  const Mesh m = LoadModel(Model("scene_external.gltf"));
  ExpectGltfScene(m);
  ExpectFlatCubeNormals(m);
}

TEST(LoadModel, GlbWithoutNormals) {
  const Mesh m = LoadModel(Model("scene.glb"));
  ExpectGltfScene(m);
  EXPECT_EQ(m.positions.size(), 16u);
  for (const Vec3& p : m.positions) {
    const Vec3 center = p.x > 3 ? Vec3(6, 1, 0) : Vec3(0, 1, 0);
    ExpectVec(m.normals[&p - m.positions.data()], Normalize(p - center));
  }
}

TEST(LoadModel, MirroringNodeKeepsTrianglesFrontFacing) {
  const Mesh m = LoadModel(Model("mirrored.gltf"));
  ASSERT_EQ(m.TriangleCount(), 1u);
  ExpectBounds(ComputeBounds(m), {-1, 0, 0}, {0, 1, 0});
  ExpectUnitNormals(m);
  for (const Vec3& n : m.normals) ExpectVec(n, {0, 0, 1});
  ExpectWindingMatchesNormals(m);
}

TEST(LoadModel, TriangleBudget) {
  LoadOptions options;
  options.max_triangles = 12;
  EXPECT_EQ(LoadModel(Model("cube.obj"), options).TriangleCount(), 12u);
  options.max_triangles = 11;
  for (const char* name :
       {"cube.obj", "cube_ascii.ply", "cube_binary.ply", "cube_ascii.stl", "cube_binary.stl"}) {
    try {
      LoadModel(Model(name), options);
      ADD_FAILURE() << name << " loaded despite the budget";
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr("12 triangles, more than the limit of 11")) << name;
    }
  }
  options.max_triangles = 23;  // 12 per instance, two instances
  EXPECT_THROW(LoadModel(Model("scene.gltf"), options), Error);
}

// --- the direct binary STL reader -------------------------------------------------

std::string LoadError(const std::string& path);

void ExpectSameMesh(const Mesh& a, const Mesh& b) {
  ASSERT_EQ(a.positions.size(), b.positions.size());
  ASSERT_EQ(a.normals.size(), b.normals.size());
  ASSERT_EQ(a.indices, b.indices);
  // Bit for bit: the renderer's output must not depend on which reader ran.
  EXPECT_EQ(std::memcmp(a.positions.data(), b.positions.data(), a.positions.size() * sizeof(Vec3)), 0);
  EXPECT_EQ(std::memcmp(a.normals.data(), b.normals.data(), a.normals.size() * sizeof(Vec3)), 0);
}

// The same corners: triangle for triangle, each corner's position and normal bit for bit,
// however the corners share vertices. What the direct STL reader promises for a file with
// facet normals; the image depends on nothing else.
void ExpectSameCorners(const Mesh& a, const Mesh& b) {
  ASSERT_EQ(a.indices.size(), b.indices.size());
  for (size_t c = 0; c < a.indices.size(); ++c) {
    const Vec3 pa = a.positions[a.indices[c]], pb = b.positions[b.indices[c]];
    const Vec3 na = a.normals[a.indices[c]], nb = b.normals[b.indices[c]];
    ASSERT_EQ(std::memcmp(&pa, &pb, sizeof pa), 0) << "corner " << c;
    ASSERT_EQ(std::memcmp(&na, &nb, sizeof na), 0) << "corner " << c;
  }
}

// A binary STL written by the test: facets of (normal, three corners).
std::string WriteBinaryStl(const std::string& name, const std::vector<std::array<Vec3, 4>>& facets) {
  const std::string path = std::string(FASTSHADE_TEST_OUT) + "/" + name;
  std::ofstream out(path, std::ios::binary);
  const std::string header(80, ' ');
  out.write(header.data(), 80);
  const auto count = static_cast<uint32_t>(facets.size());
  out.write(reinterpret_cast<const char*>(&count), 4);
  for (const auto& f : facets) {
    for (const Vec3& v : f) {
      const float xyz[3] = {v.x, v.y, v.z};
      out.write(reinterpret_cast<const char*>(xyz), sizeof xyz);
    }
    const uint16_t attribute = 0;
    out.write(reinterpret_cast<const char*>(&attribute), 2);
  }
  return path;
}

// A wavy grid with shared corners, -0 coordinates, a degenerate facet, and normals from
// the winding (or zero).
std::vector<std::array<Vec3, 4>> GridFacets(bool withNormals) {
  std::vector<std::array<Vec3, 4>> facets;
  auto at = [](int i, int j) {
    return Vec3(i == 0 ? -0.0f : 0.1f * i, 0.05f * std::sin(0.7f * i + 0.3f * j), j == 0 ? -0.0f : 0.1f * j);
  };
  for (int i = 0; i < 40; ++i) {
    for (int j = 0; j < 30; ++j) {
      const Vec3 a = at(i, j), b = at(i + 1, j), c = at(i, j + 1), d = at(i + 1, j + 1);
      for (const auto& t : {std::array<Vec3, 3>{a, c, b}, std::array<Vec3, 3>{b, c, d}}) {
        const Vec3 n = withNormals ? Normalize(Cross(t[1] - t[0], t[2] - t[0])) * 3.0f : Vec3();
        facets.push_back({n, t[0], t[1], t[2]});
      }
    }
  }
  facets.push_back({withNormals ? Vec3(0, 1, 0) : Vec3(), at(0, 0), at(0, 0), at(1, 1)});
  return facets;
}

TEST(BinaryStl, DirectReaderMatchesAssimp) {
  for (const char* name : {"cube_binary.stl"}) {  // zero normals: computed
    ExpectSameMesh(LoadModel(Model(name)), detail::LoadModelWithAssimp(Model(name)));
  }
  for (bool normals : {false, true}) {
    const std::string path =
        WriteBinaryStl(normals ? "grid_normals.stl" : "grid_zero.stl", GridFacets(normals));
    for (float crease : {180.0f, 30.0f}) {
      LoadOptions options;
      options.crease_angle_deg = crease;
      const Mesh direct = LoadModel(path, options);
      const Mesh viaAssimp = detail::LoadModelWithAssimp(path, options);
      EXPECT_EQ(direct.TriangleCount(), 2401u);
      // The loader does not validate the direct reader's mesh (valid by construction).
      EXPECT_NO_THROW(ValidateMesh(direct, path));
      if (normals) {
        ExpectSameCorners(direct, viaAssimp);
        EXPECT_EQ(direct.positions.size(), direct.indices.size());
      } else {
        ExpectSameMesh(direct, viaAssimp);
      }
    }
  }
}

// Facet normals, big enough for several of the reader's blocks (16384 facets each), a
// flat grid whose corners repeat many times: every corner keeps the assimp path's bits,
// each is a vertex of its own, numbered in corner order, at any thread count.
TEST(BinaryStl, FacetNormalsOneVertexPerCornerAtAnyThreadCount) {
  std::vector<std::array<Vec3, 4>> facets;
  while (facets.size() < 40000) {
    const int i = int(facets.size() / 2) % 200, j = int(facets.size() / 400);
    const Vec3 a(0.1f * i, 0, 0.1f * j), b(0.1f * (i + 1), 0, 0.1f * j), c(0.1f * i, 0, 0.1f * (j + 1)),
        d(0.1f * (i + 1), 0, 0.1f * (j + 1));
    facets.push_back({Vec3(0, 2, 0), a, c, b});
    facets.push_back({Vec3(0, 2, 0), b, c, d});
  }
  const std::string path = WriteBinaryStl("facets_blocks.stl", facets);
  const Mesh viaAssimp = detail::LoadModelWithAssimp(path);
  EXPECT_EQ(viaAssimp.positions.size(), 201u * 101u);  // one vertex per grid point
  Mesh reference;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    reference = LoadModel(path);
  }
  ExpectSameCorners(reference, viaAssimp);
  EXPECT_NO_THROW(ValidateMesh(reference, path));
  ASSERT_EQ(reference.positions.size(), reference.indices.size());
  for (size_t c = 0; c < reference.indices.size(); ++c) ASSERT_EQ(reference.indices[c], c);
  for (size_t threads : {2, 3, 8}) {
    tbb::global_control control(tbb::global_control::max_allowed_parallelism, threads);
    ExpectSameMesh(LoadModel(path), reference);
  }
}

TEST(BinaryStl, FileNormalsAreKept) {
  const Mesh m = LoadModel(WriteBinaryStl("grid_normals2.stl", GridFacets(true)));
  ExpectUnitNormals(m);
  // Faceted: every corner carries its facet's (unit) normal.
  for (size_t t = 0; t + 1 < m.TriangleCount(); ++t) {
    const Vec3 face = Normalize(FaceNormal(m, t));
    for (int k = 0; k < 3; ++k) ExpectVec(m.normals[m.indices[3 * t + k]], face, 1e-4f);
  }
}

TEST(BinaryStl, NonFiniteVertexIsRefused) {
  // Both paths (computed normals, file normals) find it among the welded positions; the
  // earlier corner in the file is the one reported, as on assimp's path, even when a
  // later one sits in an earlier weld chunk's range or repeats.
  for (bool normals : {false, true}) {
    auto facets = GridFacets(normals);
    facets[9][1] = Vec3(INFINITY, 0, 0);
    facets[7][2] = Vec3(1, NAN, 0);
    facets[2000][3] = Vec3(1, NAN, 0);
    facets[8][3] = Vec3(INFINITY, 0, 0);
    const std::string path = WriteBinaryStl(normals ? "nan_normals.stl" : "nan.stl", facets);
    EXPECT_EQ(LoadError(path), path + ": vertex with non-finite coordinates (1, nan, 0)");
    EXPECT_EQ(LoadError(path), [&] {
      try {
        detail::LoadModelWithAssimp(path);
      } catch (const Error& e) {
        return std::string(e.what());
      }
      return std::string("(loaded without error)");
    }());
  }
}

TEST(BinaryStl, ResultDoesNotDependOnThreadCount) {
  // Big enough to be cut into several weld chunks and smoothing parts.
  std::vector<std::array<Vec3, 4>> facets;
  for (int i = 0; i < 120; ++i) {
    for (int j = 0; j < 150; ++j) {
      auto p = [](int a, int b) { return Vec3(0.01f * a, 0.02f * std::cos(0.1f * a * b), 0.01f * b); };
      facets.push_back({Vec3(), p(i, j), p(i, j + 1), p(i + 1, j)});
      facets.push_back({Vec3(), p(i + 1, j), p(i, j + 1), p(i + 1, j + 1)});
    }
  }
  const std::string path = WriteBinaryStl("threads.stl", facets);
  for (float crease : {180.0f, 40.0f}) {
    LoadOptions options;
    options.crease_angle_deg = crease;
    Mesh reference;
    {
      tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
      reference = LoadModel(path, options);
    }
    for (size_t threads : {2, 3, 8}) {
      tbb::global_control control(tbb::global_control::max_allowed_parallelism, threads);
      ExpectSameMesh(LoadModel(path, options), reference);
      ExpectSameMesh(detail::LoadModelWithAssimp(path, options), reference);
    }
  }
}

// --- the tinyobjloader OBJ reader -------------------------------------------------------

std::string WriteText(const std::string& name, const std::string& text) {
  const std::string path = std::string(FASTSHADE_TEST_OUT) + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// A bumpy grid of quads (non-planar, so the split matters) and triangles in two objects,
// and one concave quad whose dent is its fourth corner (assimp's split starts there);
// coordinates are multiples of 1/8, which every parser rounds alike; -0 included. With
// normals: one per vertex.
std::string GridObj(bool normals) {
  std::string text = "o first\n";
  const int n = 12;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      const double y = ((i * 7 + j * 3) % 5) / 8.0;
      text += "v " + std::string(i == 0 ? "-0" : std::to_string(i * 0.5)) + " " + std::to_string(y) + " " +
              std::to_string(j * 0.5) + "\n";
      if (normals) text += "vn " + std::to_string(0.125 * (i % 3)) + " 1 " + std::string(j == 0 ? "-0" : "0.25") + "\n";
    }
  }
  auto id = [&](int i, int j) { return std::to_string(j * (n + 1) + i + 1); };
  auto corner = [&](int i, int j) { return normals ? id(i, j) + "//" + id(i, j) : id(i, j); };
  for (int j = 0; j < n; ++j) {
    if (j == n / 2) text += "o second\ng part\n";
    for (int i = 0; i < n; ++i) {
      if ((i + j) % 3 == 0) {
        text += "f " + corner(i, j) + " " + corner(i, j + 1) + " " + corner(i + 1, j) + "\n";
        text += "f " + corner(i + 1, j) + " " + corner(i, j + 1) + " " + corner(i + 1, j + 1) + "\n";
      } else {
        text += "f " + corner(i, j) + " " + corner(i, j + 1) + " " + corner(i + 1, j + 1) + " " +
                corner(i + 1, j) + "\n";
      }
    }
  }
  // A concave quad of its own: the dent at its third corner.
  const int base = (n + 1) * (n + 1);
  text += "v 0 3 0\nv 2 3 0\nv 1 3 0.25\nv 1 3 2\n";
  if (normals) text += "vn 0 1 0\nvn 0 1 0\nvn 0 1 0\nvn 0 1 0\n";
  auto extra = [&](int k) {
    const std::string v = std::to_string(base + k);
    return normals ? v + "//" + std::to_string(base + k) : v;
  };
  text += "f " + extra(1) + " " + extra(4) + " " + extra(2) + " " + extra(3) + "\n";
  return text;
}

TEST(ObjReader, SameMeshAsAssimp) {
  std::vector<std::string> paths = {Model("cube.obj"), Model("tetra_nonormals.obj"),
                                    Model("multi_group.obj"), Model("mixed_primitives.obj")};
  paths.push_back(WriteText("grid_quads.obj", GridObj(false)));
  paths.push_back(WriteText("grid_quads_normals.obj", GridObj(true)));
  for (const std::string& path : paths) {
    for (float crease : {180.0f, 30.0f}) {
      LoadOptions options;
      options.crease_angle_deg = crease;
      // The tinyobjloader reader takes these files (it is not bypassed)...
      const std::optional<Mesh> direct = detail::LoadObjWithTinyobj(path, ReadText(path), options);
      ASSERT_TRUE(direct.has_value()) << path;
      // ...and gives assimp's mesh, bit for bit.
      ExpectSameMesh(*direct, detail::LoadModelWithAssimp(path, options));
      ExpectSameMesh(LoadModel(path, options), *direct);
    }
  }
}

TEST(ObjReader, ConcaveQuadIsSplitAtItsDent) {
  // Counter-clockwise, the dent (1, 0.25) is the second corner: a fan from the first
  // corner would make one triangle clockwise (outside the quad).
  const Mesh m = LoadModel(WriteText("dent.obj", "v 0 0 0\nv 2 0 0\nv 1 0.25 0\nv 1 2 0\nf 2 3 4 1\n"));
  ASSERT_EQ(m.TriangleCount(), 2u);
  // Split from the dent: both triangles contain it, and both face +z as the quad does.
  for (size_t t = 0; t < 2; ++t) {
    bool hasDent = false;
    for (int k = 0; k < 3; ++k) hasDent = hasDent || m.positions[m.indices[3 * t + k]].y == 0.25f;
    EXPECT_TRUE(hasDent) << "triangle " << t;
    EXPECT_GT(FaceNormal(m, t).z, 0.0f);
  }
}

TEST(ObjReader, DecimalsAreReadAsAssimpReadsThem) {
  // Six-digit decimals (as most writers print), where tinyobjloader's own parse and
  // assimp's round differently now and then: the reader takes assimp's floats.
  std::string text;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> coord(-3.0, 3.0);
  const int n = 30;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      char line[96];
      std::snprintf(line, sizeof line, "v %.6f %.6f %.6f\n", i * 0.1 + coord(rng) * 1e-3, coord(rng) * 0.1,
                    j * 0.1 + coord(rng) * 1e-3);
      text += line;
    }
  }
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i + 1;
      text += "f " + std::to_string(a) + " " + std::to_string(a + n + 1) + " " + std::to_string(a + 1) + "\n";
      text += "f " + std::to_string(a + 1) + " " + std::to_string(a + n + 1) + " " + std::to_string(a + n + 2) + "\n";
    }
  }
  const std::string path = WriteText("decimals.obj", text);
  ASSERT_TRUE(detail::LoadObjWithTinyobj(path, text, {}).has_value());
  ExpectSameMesh(LoadModel(path), detail::LoadModelWithAssimp(path));
  // Also with file normals.
  std::string withNormals;
  for (size_t at = 0; at < text.size();) {
    const size_t eol = text.find('\n', at);
    const std::string line = text.substr(at, eol - at);
    at = eol + 1;
    if (line[0] == 'v') {
      withNormals += line + "\nvn" + line.substr(1) + "\n";
    } else {
      std::string f = "f";
      size_t k = 1;
      while (k < line.size()) {
        const size_t next = line.find(' ', k + 1);
        const std::string id = line.substr(k + 1, next == std::string::npos ? std::string::npos : next - k - 1);
        f += " " + id + "//" + id;
        k = next == std::string::npos ? line.size() : next;
      }
      withNormals += f + "\n";
    }
  }
  const std::string normalsPath = WriteText("decimals_normals.obj", withNormals);
  ASSERT_TRUE(detail::LoadObjWithTinyobj(normalsPath, withNormals, {}).has_value());
  ExpectSameMesh(LoadModel(normalsPath), detail::LoadModelWithAssimp(normalsPath));
}

TEST(ObjReader, LeavesWhatItDoesNotModelToAssimp) {
  // The cases are test_obj_reader's too (reader_compare.h).
  const auto& cases = reader_tests::kObjCasesHandedOn;
  for (const reader_tests::ObjTextCase& c : cases) {
    const std::string path = WriteText(c.name, c.text);
    // LoadModel then loads through assimp: the same mesh as the assimp path.
    ExpectSameMesh(LoadModel(path), detail::LoadModelWithAssimp(path));
    if (std::string(c.name) == "some_normals.obj" || std::string(c.name) == "zero_normal.obj") {
      EXPECT_FALSE(detail::LoadObjWithTinyobj(path, c.text, {}).has_value()) << c.name;
    }
  }
}

// --- the weld ---------------------------------------------------------------------------

TEST(WeldCorners, FirstOccurrenceOrderForAnyChunkCount) {
  std::mt19937 rng(7);
  std::vector<std::array<uint32_t, 3>> keys(50000);
  for (auto& k : keys) k = {static_cast<uint32_t>(rng() % 97), static_cast<uint32_t>(rng() % 89), 5};
  // Reference: a map, in order.
  std::map<std::array<uint32_t, 3>, uint32_t> seen;
  std::vector<uint32_t> expectIndex, expectFirst;
  for (size_t c = 0; c < keys.size(); ++c) {
    auto [it, fresh] = seen.emplace(keys[c], static_cast<uint32_t>(seen.size()));
    if (fresh) expectFirst.push_back(static_cast<uint32_t>(c));
    expectIndex.push_back(it->second);
  }
  for (size_t chunks : {1, 2, 3, 7, 64}) {
    for (size_t expected : {0, 1, 100000}) {
      std::vector<uint32_t> index(keys.size());
      const auto first = detail::WeldCorners<3>(
          keys.size(), [&](size_t c) { return keys[c]; }, index.data(), chunks, expected);
      EXPECT_EQ(first, expectFirst) << chunks << " chunks";
      EXPECT_EQ(index, expectIndex) << chunks << " chunks";
    }
  }
}

TEST(WeldCorners, ManyDuplicatesAcrossChunksSameAtAnyThreadCount) {
  // Few distinct keys, each repeated all over: nearly every vertex of every chunk after
  // the first is first seen in an earlier chunk (the links of steps 2 and 3), and the
  // default chunk count follows the thread count. The mesh must be the serial one.
  std::mt19937 rng(11);
  std::vector<std::array<uint32_t, 3>> keys(300000);
  for (auto& k : keys) {
    const uint32_t v = static_cast<uint32_t>(rng() % 5003);
    k = {v * 2654435761u, v % 7, v / 7};
  }
  std::map<std::array<uint32_t, 3>, uint32_t> seen;
  std::vector<uint32_t> expectIndex, expectFirst;
  for (size_t c = 0; c < keys.size(); ++c) {
    auto [it, fresh] = seen.emplace(keys[c], static_cast<uint32_t>(seen.size()));
    if (fresh) expectFirst.push_back(static_cast<uint32_t>(c));
    expectIndex.push_back(it->second);
  }
  for (size_t threads : {1, 2, 3, 8}) {
    tbb::global_control control(tbb::global_control::max_allowed_parallelism, threads);
    for (size_t chunks : {size_t{0}, threads * 5}) {
      std::vector<uint32_t> index(keys.size());
      const auto first = detail::WeldCorners<3>(
          keys.size(), [&](size_t c) { return keys[c]; }, index.data(), chunks);
      EXPECT_EQ(first, expectFirst) << threads << " threads, " << chunks << " chunks";
      EXPECT_EQ(index, expectIndex) << threads << " threads, " << chunks << " chunks";
    }
  }
}

TEST(WeldCorners, ChunksOfManyPiecesGiveTheSerialResult) {
  // Over 2^18 corners a chunk: each chunk's first step runs in pieces (each with its own
  // cache of recent keys, on whichever thread is free), and a key's candidates then come
  // from several pieces. Keys repeat both nearby (as a mesh's do) and far apart.
  std::mt19937 rng(23);
  std::vector<std::array<uint32_t, 3>> keys((size_t{1} << 18) * 5 / 2 + 17);
  for (size_t c = 0; c < keys.size(); ++c) {
    const uint32_t v = rng() % 4 == 0 ? static_cast<uint32_t>(rng() % 40000)
                                      : static_cast<uint32_t>(c / 6 + rng() % 64);
    keys[c] = {v, v ^ 0x5bd1e995u, 1};
  }
  std::unordered_map<uint64_t, uint32_t> seen;
  std::vector<uint32_t> expectIndex, expectFirst;
  for (size_t c = 0; c < keys.size(); ++c) {
    auto [it, fresh] = seen.emplace(keys[c][0], static_cast<uint32_t>(seen.size()));
    if (fresh) expectFirst.push_back(static_cast<uint32_t>(c));
    expectIndex.push_back(it->second);
  }
  for (size_t threads : {1, 2, 4}) {
    tbb::global_control control(tbb::global_control::max_allowed_parallelism, threads);
    for (size_t chunks : {1, 2, 3}) {
      std::vector<uint32_t> index(keys.size());
      const auto first = detail::WeldCorners<3>(
          keys.size(), [&](size_t c) { return keys[c]; }, index.data(), chunks);
      EXPECT_EQ(first, expectFirst) << threads << " threads, " << chunks << " chunks";
      EXPECT_EQ(index, expectIndex) << threads << " threads, " << chunks << " chunks";
    }
  }
}

TEST(WeldCorners, AllDistinctGrowsTheTable) {
  std::vector<uint32_t> index(100000);
  const auto first = detail::WeldCorners<6>(
      index.size(),
      [](size_t c) {
        const auto v = static_cast<uint32_t>(c);
        return detail::WeldKey<6>{v, 0, 0, 0, 0, v * 3};
      },
      index.data(), 3, 10);
  ASSERT_EQ(first.size(), index.size());
  for (size_t c = 0; c < index.size(); ++c) {
    ASSERT_EQ(index[c], c);
    ASSERT_EQ(first[c], c);
  }
}

// --- ComputeSmoothNormals -----------------------------------------------------------

TEST(ComputeSmoothNormals, CubeWithCreaseIsFlat) {
  Mesh m = CubeMesh();
  ComputeSmoothNormals(m, 30);
  EXPECT_EQ(m.TriangleCount(), 12u);
  EXPECT_EQ(m.positions.size(), 24u);
  ExpectUnitNormals(m);
  ExpectFlatCubeNormals(m);
  for (const Vec3& n : m.normals) {
    EXPECT_NEAR(std::abs(n.x) + std::abs(n.y) + std::abs(n.z), 1.0f, kEps);  // axis-aligned
  }
}

TEST(ComputeSmoothNormals, CubeFullySmoothGivesDiagonals) {
  Mesh m = CubeMesh();
  ComputeSmoothNormals(m, 180);
  EXPECT_EQ(m.TriangleCount(), 12u);
  EXPECT_EQ(m.positions.size(), 8u);
  ExpectUnitNormals(m);
  ExpectRadialNormals(m);
}

TEST(ComputeSmoothNormals, CreaseThresholdIsInclusiveOfSmallerAngles) {
  // Cube faces meet at 90 degrees: split below that, smooth above.
  Mesh sharp = CubeMesh();
  ComputeSmoothNormals(sharp, 89);
  EXPECT_EQ(sharp.positions.size(), 24u);
  Mesh smooth = CubeMesh();
  ComputeSmoothNormals(smooth, 91);
  EXPECT_EQ(smooth.positions.size(), 8u);
  ExpectRadialNormals(smooth);
}

TEST(ComputeSmoothNormals, UnsharedCornersAtOnePositionAreWelded) {
  // The cube as an STL would store it: three fresh vertices per triangle.
  const Mesh shared = CubeMesh();
  Mesh soup;
  for (uint32_t i : shared.indices) {
    soup.indices.push_back(static_cast<uint32_t>(soup.positions.size()));
    soup.positions.push_back(shared.positions[i]);
  }
  ComputeSmoothNormals(soup);
  EXPECT_EQ(soup.positions.size(), 8u);
  ExpectRadialNormals(soup);
}

TEST(ComputeSmoothNormals, WeightsByCornerAngle) {
  // At the origin: the +z side is two triangles of 45 degrees each, the +y side one of 90.
  // Angle weighting gives them equal say; counting faces or area would not.
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}};
  m.indices = {0, 1, 2, 0, 2, 3, 0, 4, 1};
  ComputeSmoothNormals(m);
  ASSERT_EQ(m.positions.size(), 5u);
  for (size_t i = 0; i < m.positions.size(); ++i) {
    if (Length(m.positions[i]) == 0.0f) ExpectVec(m.normals[i], Normalize(Vec3(0, 1, 1)));
  }
}

TEST(ComputeSmoothNormals, DegenerateTrianglesContributeNothing) {
  Mesh reference = CubeMesh();
  ComputeSmoothNormals(reference);

  Mesh m = CubeMesh();
  m.positions.push_back({0.5f, 0.5f, 0.5f});   // 8: a duplicate of corner 7
  m.positions.push_back({2, 2, 2});            // 9: used only by degenerate triangles
  m.indices.insert(m.indices.end(), {0, 7, 7,  // repeated index
                                     0, 7, 8,  // zero area via a duplicate position
                                     0, 0, 9,  // only degenerate faces touch vertex 9
                                     9, 9, 9});
  ComputeSmoothNormals(m);
  ASSERT_EQ(m.TriangleCount(), 16u);
  ExpectUnitNormals(m);
  // Corners of the cube keep exactly the normals they had without the degenerate faces.
  for (size_t i = 0; i < m.positions.size(); ++i) {
    if (m.positions[i].x == 2.0f) continue;
    ExpectVec(m.normals[i], Normalize(m.positions[i]));
  }
  for (size_t i = 0; i < m.normals.size(); ++i) {
    EXPECT_TRUE(std::isfinite(m.normals[i].x) && std::isfinite(m.normals[i].y) &&
                std::isfinite(m.normals[i].z));
  }
}

TEST(ComputeSmoothNormals, OpposingFacesFallBackToAFaceNormal) {
  // A triangle and its back side: the sums cancel, yet no normal may be zero.
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.indices = {0, 1, 2, 0, 2, 1};
  ComputeSmoothNormals(m);
  ExpectUnitNormals(m);
}

// The corner angles are Cephes' atan (geometry/face_geometry.h) instead of std::atan2:
// its stated bound, 2.4e-16 relative, rounded to the same float. Held here on a sweep
// of ratios from 1e-12 to 1e12 of both signs, the reductions' edges (0.66, tan(3pi/8)),
// and x = +-0.
TEST(FaceGeometry, CornerAngleIsAtan2WithinItsBound) {
  std::vector<std::pair<double, double>> cases = {{1, 0.0}, {1, -0.0}, {1, 1}, {1, -1},
                                                  {0.66, 1}, {std::nextafter(0.66, 1.0), 1},
                                                  {2.41421356237309504880, 1}, {1e-300, 1}, {1e300, 1e-300}};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> exponent(-12, 12), mantissa(0.5, 1.0);
  for (int i = 0; i < 200000; ++i) {
    const double y = mantissa(rng) * std::pow(10.0, exponent(rng) / 2);
    const double x = (i % 2 ? -1 : 1) * mantissa(rng) * std::pow(10.0, exponent(rng) / 2);
    cases.push_back({y, x});
  }
  double worst = 0;
  int floatsDiffer = 0;
  for (const auto& [y, x] : cases) {
    const double want = std::atan2(y, x), got = geometry::CornerAngle(y, x);
    worst = std::max(worst, std::abs(got - want) / want);
    floatsDiffer += static_cast<float>(got) != static_cast<float>(want);
  }
  EXPECT_LE(worst, 2.4e-16);
  EXPECT_EQ(floatsDiffer, 0);
}

// ComputeFaceGeometry (SIMD) is FaceGeometryOf (scalar) bit for bit on every compiled
// target this CPU runs: random triangles, slivers, right and obtuse corners, repeated
// and collinear corners, and sizes whose cross product underflows or overflows.
// Per compiled SIMD target (Highway's parametric tests: the target is set up and reset
// around each test, whatever it asserts).
class FaceGeometryPerTarget : public hwy::TestWithParamTarget {};
HWY_TARGET_INSTANTIATE_TEST_SUITE_P(FaceGeometryPerTarget);

TEST_P(FaceGeometryPerTarget, SimdMatchesTheScalarReference) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1, 1);
  std::vector<Vec3> positions;
  auto add = [&](Vec3 a, Vec3 b, Vec3 c) {
    positions.push_back(a), positions.push_back(b), positions.push_back(c);
  };
  for (int i = 0; i < 1000; ++i) add({u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)});
  for (int i = 0; i < 100; ++i) {
    const Vec3 a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)};
    add(a, b, a + (b - a) * 0.5f + Vec3(0, 1e-6f * u(rng), 0));  // slivers
    add(a, b, a + (b - a) * 0.25f);                                // collinear
  }
  add({0, 0, 0}, {1, 0, 0}, {0, 1, 0});        // right corner: dot exactly 0
  add({0, 0, 0}, {1, 0, 0}, {-5, 0.1f, 0});    // obtuse corner
  add({1, 2, 3}, {1, 2, 3}, {1, 2, 3});        // one point
  add({0, 0, 0}, {1e-30f, 0, 0}, {0, 1e-30f, 0});  // cross product underflows to 0
  add({-3e38f, 0, 0}, {3e38f, 0, 0}, {0, 3e38f, 3e38f});  // finite, cross product too
  add({-3e38f, -3e38f, 0}, {3e38f, -3e38f, 0}, {0, 3e38f, 3e38f});  // length overflows
  std::vector<uint32_t> indices(positions.size());
  for (size_t i = 0; i < indices.size(); ++i) indices[i] = static_cast<uint32_t>(i);
  std::shuffle(indices.begin() + 3, indices.end() - 3, rng);  // mixed-up triangles too
  const size_t count = indices.size() / 3;
  auto bits = [](float f) {
    uint32_t b;
    std::memcpy(&b, &f, sizeof b);
    return b;
  };
  {
    for (size_t first : {size_t{0}, size_t{1}, size_t{5}}) {  // unaligned starts, short tails
      std::vector<geometry::FaceGeometry> simd(count - first);
      geometry::ComputeFaceGeometry(positions.data(), indices.data() + 3 * first, count - first, simd.data());
      for (size_t t = first; t < count; ++t) {
        const geometry::FaceGeometry want = geometry::FaceGeometryOf(
            positions[indices[3 * t]], positions[indices[3 * t + 1]], positions[indices[3 * t + 2]]);
        const geometry::FaceGeometry& got = simd[t - first];
        SCOPED_TRACE("triangle " + std::to_string(t));
        for (int k = 0; k < 3; ++k) {
          ASSERT_EQ(bits(got.normal[k]), bits(want.normal[k]));
          ASSERT_EQ(bits(got.weight[k]), bits(want.weight[k]));
        }
      }
    }
  }
}

// --- ValidateMesh ---------------------------------------------------------------------

TEST(ValidateMesh, AcceptsAGoodMesh) {
  Mesh m = CubeMesh();
  ComputeSmoothNormals(m);
  EXPECT_NO_THROW(ValidateMesh(m, "cube"));
}

TEST(ValidateMesh, Messages) {
  auto message = [](const Mesh& m) -> std::string {
    try {
      ValidateMesh(m, "model.obj");
    } catch (const Error& e) {
      return e.what();
    }
    return "(no error)";
  };
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  m.indices = {0, 1, 2, 0, 1, 99};
  EXPECT_EQ(message(m), "model.obj: triangle 1 has vertex index 99 out of range (3 vertices)");
  m.indices = {0, 1, 2, 0};
  EXPECT_EQ(message(m), "model.obj: index count 4 is not a multiple of 3");
  m.indices = {0, 1, 2};
  m.positions[1].y = NAN;
  EXPECT_EQ(message(m), "model.obj: vertex 1 has a non-finite position (1, nan, 0)");
  m.positions[1].y = 0;
  m.normals.pop_back();
  EXPECT_EQ(message(m), "model.obj: 2 normals for 3 vertices");
  m.normals.push_back({INFINITY, 0, 0});
  EXPECT_EQ(message(m), "model.obj: vertex 2 has a non-finite normal (inf, 0, 0)");
}

// ValidateMesh checks big meshes in parallel blocks; the error it reports is still the
// first bad item in order, whichever block finds one first, at any thread count.
TEST(ValidateMesh, ReportsTheFirstBadItemOfABigMesh) {
  auto message = [](const Mesh& m, int threads) -> std::string {
    std::string what = "(no error)";
    parallel::WithThreads(threads, [&] {
      try {
        ValidateMesh(m, "big.stl");
      } catch (const Error& e) {
        what = e.what();
      }
    });
    return what;
  };
  Mesh m;
  m.positions.assign(300000, Vec3(1, 2, 3));
  m.normals.assign(300000, Vec3(0, 0, 1));
  for (uint32_t i = 0; i < 900000; ++i) m.indices.push_back(i % 300000);
  for (int threads : {1, 2, 4}) {
    EXPECT_EQ(message(m, threads), "(no error)");
    Mesh bad = m;
    bad.indices[800000] = 300000;
    bad.indices[500001] = 400000;
    EXPECT_EQ(message(bad, threads), "big.stl: triangle 166667 has vertex index 400000 out of range (300000 vertices)");
    bad = m;
    bad.positions[290000].z = INFINITY;
    bad.positions[123456].x = -NAN;
    EXPECT_EQ(message(bad, threads), "big.stl: vertex 123456 has a non-finite position (-nan, 2, 3)");
    bad = m;
    bad.normals[299999].y = NAN;
    bad.normals[16384].x = -INFINITY;
    EXPECT_EQ(message(bad, threads), "big.stl: vertex 16384 has a non-finite normal (-inf, 0, 1)");
  }
}

// --- bad files ------------------------------------------------------------------------

std::string LoadError(const std::string& path) {
  try {
    LoadModel(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "(loaded without error)";
}

struct BadCase {
  const char* file;
  const char* problem;
};

class BadFile : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadFile, ThrowsOneLineNamingTheFile) {
  const std::string path = Bad(GetParam().file);
  const std::string message = LoadError(path);
  EXPECT_THAT(message, StartsWith(path + ": "));
  EXPECT_THAT(message, HasSubstr(GetParam().problem));
  EXPECT_THAT(message, Not(HasSubstr("\n")));
}

INSTANTIATE_TEST_SUITE_P(
    LoadModel, BadFile,
    ::testing::Values(
        BadCase{"does_not_exist.obj", "no such file"},
        BadCase{"model.xyz", "unknown model format '.xyz'"},
        BadCase{"truncated_binary.stl",
                "truncated binary STL: header claims 12 triangles (684 bytes), the file has "
                "351 bytes"},
        BadCase{"huge_claim.stl", "truncated binary STL: header claims 1000000000 triangles"},
        BadCase{"truncated_ascii.stl", "truncated ASCII STL: no 'endsolid' at the end"},
        BadCase{"garbage.stl", "contains no triangles"},
        BadCase{"missing_number_ascii.stl", "line 5: 'vertex' needs three numbers"},
        BadCase{"not_a_number_ascii.stl", "line 5: 'vertex' needs three numbers, found 'abc'"},
        BadCase{"not_a_number_ascii.ply", "malformed PLY: 'abc' is not a number in 'vertex' element 1"},
        BadCase{"truncated.ply",
                "truncated PLY: header claims 6 'face' elements, the file "
                "ends after 3"},
        BadCase{"truncated_ascii.ply",
                "truncated PLY: header claims 6 'face' elements, the "
                "file ends after 0"},
        BadCase{"huge_claim.ply",
                "truncated PLY: header claims 1000000000 'vertex' "
                "elements, the file ends after 4"},
        BadCase{"garbage.obj", "not a text OBJ file"},
        BadCase{"truncated.obj", "line 6: face with only 2 vertices"},
        BadCase{"out_of_range.obj",
                "line 5: face uses vertex 9 but the file has only 3 "
                "vertices"},
        BadCase{"nan.obj", "non-finite coordinates (nan, 0, 0)"},
        BadCase{"empty.obj", "contains no triangles"},
        BadCase{"lines_only.obj", "contains no triangles"},
        BadCase{"missing_buffer.gltf", "could not open referenced file \"missing.bin\""},
        BadCase{"truncated.gltf", "malformed glTF JSON: parse error at line"},
        BadCase{"truncated.glb", "truncated GLB: header says 1196 bytes, the file has 700"}),
    [](const ::testing::TestParamInfo<BadCase>& param) {
      std::string name = param.param.file;
      for (char& c : name) {
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      }
      return name;
    });

TEST(LoadModel, DirectoryIsNotAModel) {
  const std::string path = std::string(FASTSHADE_TEST_DATA) + "/models";
  EXPECT_THAT(LoadError(path), HasSubstr(path + ": is a directory"));
}

TEST(LoadModel, HugeClaimsAreRefusedQuickly) {
  // Refused from the header against the file size, before anything is allocated for the
  // claim (assimp alone would try to allocate for 10^9 PLY vertices).
  for (const char* name : {"huge_claim.ply", "huge_claim.stl"}) {
    const auto start = std::chrono::steady_clock::now();
    EXPECT_THROW(LoadModel(Bad(name)), Error);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_LT(seconds, 1.0) << name;
  }
}

TEST(LoadModel, PrintsNothing) {
  // assimp must stay silent: the caller's one error line is the only output.
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  for (const char* name : {"cube.obj", "scene.gltf", "scene.glb", "cube_ascii.stl"}) {
    LoadModel(Model(name));
  }
  for (const char* name : {"garbage.obj", "garbage.stl", "truncated.ply", "empty.obj",
                           "missing_buffer.gltf", "out_of_range.obj", "nan.obj"}) {
    LoadError(Bad(name));
  }
  const std::string out = ::testing::internal::GetCapturedStdout();
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(out, "");
  EXPECT_EQ(err, "");
}

}  // namespace
}  // namespace fastshade
