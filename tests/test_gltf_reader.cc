// The direct glTF 2.0 reader (src/io/gltf_mesh.cc, detail::LoadGltf) against the assimp
// path (detail::LoadModelWithAssimp): the same mesh, bit for bit, on every glTF and GLB
// of tests/data/models (tests/data/models/make_models.py, make_gltf_models.py) and of
// assimp's test models (/usr/share/assimp/models/glTF2, Debian's assimp-testmodels),
// or both refusing; the files where they differ on purpose are listed with the reason.
// Then what only the direct reader does right, its messages, and the hostile file of
// the hostile-inputs issue.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "fastshade/error.h"
#include "fastshade/io.h"
#include "fastshade/mesh.h"
#include "io/model_reader.h"
#include "reader_compare.h"

namespace fastshade {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;

const std::string kData = FASTSHADE_TEST_DATA;
const std::string kAssimpModels = "/usr/share/assimp/models/glTF2";

using reader_tests::Attempt;
using reader_tests::ExpectSameMesh;
using reader_tests::Outcome;

std::vector<std::string> GltfFilesUnder(const std::string& dir) {
  std::vector<std::string> files;
  if (!fs::is_directory(dir)) return files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    const std::string ext = entry.path().extension().string();
    if (entry.is_regular_file() && (ext == ".gltf" || ext == ".glb")) files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The files where the two paths differ on purpose.
enum class Difference {
  // assimp refuses the file over something the direct reader never reads (materials,
  // names, texture coordinates). Both refusing is fine too (a precheck may refuse them).
  kAssimpRefusesWhatIsNotRead,
  // assimp reads the file wrongly; the direct reader's mesh is checked by its own test.
  kAssimpMisreads,
};

struct KnownDifference {
  const char* file;  // the end of its path
  Difference difference;
  const char* why;
};

constexpr KnownDifference kKnownDifferences[] = {
    {"issue_3269/texcoord_crash.gltf", Difference::kAssimpRefusesWhatIsNotRead,
     "TEXCOORD_1 without TEXCOORD_0 (texture coordinates are not read)"},
    {"wrongTypes/badExtension.gltf", Difference::kAssimpRefusesWhatIsNotRead,
     "a material's KHR_texture_transform is not an object (materials are not read)"},
    {"wrongTypes/badNumber.gltf", Difference::kAssimpRefusesWhatIsNotRead,
     "a material's texture scale is not a number (materials are not read)"},
    {"wrongTypes/badObject.gltf", Difference::kAssimpRefusesWhatIsNotRead,
     "a material's pbrMetallicRoughness is not an object (materials are not read)"},
    {"wrongTypes/badUint.gltf", Difference::kAssimpRefusesWhatIsNotRead,
     "a material's texture index is not an integer (materials are not read)"},
    {"wrongTypes/badString.gltf", Difference::kAssimpRefusesWhatIsNotRead,
     "the scene's name is a number (names are not read)"},
    {"models/other/cube_bad_material.gltf", Difference::kAssimpRefusesWhatIsNotRead,
     "a material's normal texture scale is a string (materials are not read; a warning says so)"},
    {"models/gltf/quantized.gltf", Difference::kAssimpMisreads,
     "KHR_mesh_quantization: assimp copies the integers' bytes into floats"},
};

const KnownDifference* KnownDifferenceOf(const std::string& path) {
  for (const KnownDifference& k : kKnownDifferences) {
    if (EndsWith(path, k.file)) return &k;
  }
  return nullptr;
}

// Every model: the direct reader (through LoadModel, which also runs the prechecks and
// ValidateMesh) and the assimp path give the same mesh or both refuse, with computed
// normals smooth and with a crease.
TEST(GltfReader, SameMeshAsAssimpOnEveryModel) {
  std::vector<std::string> files = GltfFilesUnder(kData + "/models");
  const std::vector<std::string> assimpFiles = GltfFilesUnder(kAssimpModels);
  if (assimpFiles.empty()) {
    std::cout << "[ NOTE     ] " << kAssimpModels << " is missing (apt-get install assimp-testmodels): "
              << "only the project's own models are compared\n";
  }
  files.insert(files.end(), assimpFiles.begin(), assimpFiles.end());
  ASSERT_GE(files.size(), 10u);
  int same = 0, bothRefuse = 0, known = 0;
  for (const std::string& path : files) {
    for (float crease : {180.0f, 30.0f}) {
      LoadOptions options;
      options.crease_angle_deg = crease;
      const std::string what = path + " (crease " + std::to_string(int(crease)) + ")";
      const Outcome direct = Attempt([&] { return LoadModel(path, options); });
      // LoadModel's mesh is the direct reader's (the file reached it, not assimp).
      // (Unless the file is not glTF 2: LoadGltf hands glTF 1.0 to assimp, and LoadModel's
      // mesh is assimp's as well.)
      if (direct.mesh) {
        const std::optional<Mesh> own = detail::LoadGltf(path, options);
        if (own) ExpectSameMesh(*direct.mesh, *own, what + ": LoadModel and LoadGltf");
      }
      const KnownDifference* knownDifference = KnownDifferenceOf(path);
      if (knownDifference != nullptr && knownDifference->difference != Difference::kAssimpRefusesWhatIsNotRead) {
        ++known;
        EXPECT_TRUE(direct.mesh.has_value()) << what << ": " << direct.error;
        continue;
      }
      const Outcome viaAssimp = Attempt([&] { return detail::LoadModelWithAssimp(path, options); });
      if (knownDifference != nullptr) {
        ++known;
        EXPECT_FALSE(viaAssimp.mesh.has_value()) << what << ": no longer differs (" << knownDifference->why << ")";
        continue;
      }
      if (direct.mesh && viaAssimp.mesh) {
        ExpectSameMesh(*direct.mesh, *viaAssimp.mesh, what);
        ++same;
      } else {
        EXPECT_EQ(direct.mesh.has_value(), viaAssimp.mesh.has_value())
            << what << ": direct '" << direct.error << "', assimp '" << viaAssimp.error << "'";
        bothRefuse += !direct.mesh && !viaAssimp.mesh;
      }
    }
  }
  std::cout << "[ NOTE     ] " << files.size() << " files, twice each: " << same << " the same mesh, " << bothRefuse
            << " refused by both, " << known << " known differences\n";
}

// Where both refuse for the same reason, they say it alike.
TEST(GltfReader, RefusesAsAssimpDoes) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {kAssimpModels + "/BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb",
       "vertex with non-finite coordinates (-inf, -0.5, 0.5)"},
      {kAssimpModels + "/TestNoRootNode/SceneWithoutNodes.gltf", "contains no triangles"},
      {kAssimpModels + "/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_00.gltf", "contains no triangles, only points or lines (which are not drawn)"},
      {kAssimpModels + "/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_10.gltf", "contains no triangles, only points or lines (which are not drawn)"},
  };
  if (!fs::is_directory(kAssimpModels)) GTEST_SKIP() << kAssimpModels << " is missing";
  for (const auto& [path, problem] : cases) {
    EXPECT_EQ(Attempt([&] { return LoadModel(path); }).error, path + ": " + problem);
    EXPECT_EQ(Attempt([&] { return detail::LoadModelWithAssimp(path); }).error, path + ": " + problem);
  }
}

// Every broken glTF and GLB of tests/data/bad: one line naming the file and the problem.
TEST(GltfReader, MessagesOfTheBrokenFiles) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"huge_claim.glb", "glTF buffer 0 claims 12000000000 bytes, the GLB's BIN chunk has 36"},
      {"huge_claim.gltf",
       "glTF accessor 0 (1000000000 elements of 12 bytes, 12 apart, from byte 0) does not fit in bufferView 0 (36 "
       "bytes)"},
      {"huge_claim_buffer.gltf", "glTF buffer 0 claims 12000000000 bytes, its data uri holds 36"},
      {"missing_buffer.gltf",
       "glTF buffer 0 could not open referenced file \"missing.bin\" (No such file or directory)"},
      {"no_position.gltf", "glTF mesh 0 primitive 0 has no POSITION attribute"},
      {"truncated.glb", "truncated GLB: header says 1196 bytes, the file has 700"},
  };
  for (const auto& [name, problem] : cases) {
    const std::string path = kData + "/bad/" + name;
    EXPECT_EQ(Attempt([&] { return LoadModel(path); }).error, path + ": " + problem);
  }
  const std::string truncated = kData + "/bad/truncated.gltf";
  EXPECT_THAT(Attempt([&] { return LoadModel(truncated); }).error,
              StartsWith(truncated + ": malformed glTF JSON: parse error at line 60, column 75: syntax error"));
}

// tests/data/bad/assimp_gltf_overflow.gltf (the hostile-inputs issue): assimp 5.2.5 reads
// past a heap buffer on it, through the skin's inverseBindMatrices, whose accessor's
// byteOffset of 1 puts its last byte past its bufferView (assimp checks count * stride
// against the view's length, not offset + count * stride). Nothing else in the file is
// wrong, and skins are not read: the mesh is read, and it is the mesh of the file the
// hostile one was made from (assimp's simple_skin.gltf, where that byteOffset is 0), as
// assimp reads that one. The file never reaches assimp (run under ASan, it would abort).
TEST(GltfReader, AssimpOverflowFileIsReadSafely) {
  const std::string path = kData + "/bad/assimp_gltf_overflow.gltf";
  const std::optional<Mesh> direct = detail::LoadGltf(path, {});
  ASSERT_TRUE(direct.has_value());
  const Mesh mesh = LoadModel(path);
  ExpectSameMesh(mesh, *direct, "LoadModel and LoadGltf");
  EXPECT_EQ(mesh.TriangleCount(), 8u);
  const Bounds bounds = ComputeBounds(mesh);
  EXPECT_EQ(bounds.lo.x, 0.0f);
  EXPECT_EQ(bounds.hi.y, 2.0f);
  const std::string original = kAssimpModels + "/simple_skin/simple_skin.gltf";
  if (!fs::exists(original)) GTEST_SKIP() << original << " is missing";
  ExpectSameMesh(mesh, detail::LoadModelWithAssimp(original), "the hostile file and simple_skin.gltf");
}

// KHR_mesh_quantization (make_gltf_models.py, quantized_gltf): normalized shorts and bytes
// as glTF prescribes (c / 32767, max(c / 127, -1)), unsigned shorts as their value, under
// the node's scale of 2.
TEST(GltfReader, QuantizedPositionsAndNormals) {
  const Mesh m = LoadModel(kData + "/models/gltf/quantized.gltf");
  ASSERT_EQ(m.TriangleCount(), 4u);
  const std::vector<Vec3> expected = {
      {-2, -2, 0}, {2, -2, 0}, {-2, 2, 0}, {2, 2, 2 * (16384.0f / 32767.0f)}, {0, 0, 10}, {8, 0, 10},
      {0, 6, 10},  {-2, 0, 0}, {2, 0, 0},  {0, 2, 2 * (64.0f / 127.0f)}};
  for (const Vec3& e : expected) {
    const bool found = std::any_of(m.positions.begin(), m.positions.end(), [&](const Vec3& p) {
      return std::abs(p.x - e.x) < 1e-6f && std::abs(p.y - e.y) < 1e-6f && std::abs(p.z - e.z) < 1e-6f;
    });
    EXPECT_TRUE(found) << e.x << " " << e.y << " " << e.z;
  }
  // The byte normals of the first primitive, through the scale's inverse transpose.
  for (size_t v = 0; v < m.positions.size(); ++v) {
    const Vec3 p = m.positions[v], n = m.normals[v];
    if (p.x == 2 && p.y == 2) {
      EXPECT_NEAR(n.x, std::sqrt(0.5f), 1e-6f);
    } else if (p.x == -2 && p.y == 2) {
      EXPECT_EQ(n.y, -1.0f);
    } else if (p.y == -2) {
      EXPECT_EQ(n.z, 1.0f);
    }
  }
}

// Sparse accessors with 8-, 16- and 32-bit indices give the same mesh (the files differ
// only in the index type), and that is assimp's mesh of each (the test above).
TEST(GltfReader, SparseIndicesOfEveryType) {
  const Mesh reference = LoadModel(kData + "/models/gltf/sparse.gltf");
  EXPECT_EQ(reference.TriangleCount(), 10u);
  for (const char* name : {"sparse_u8.gltf", "sparse_u32.gltf"}) {
    ExpectSameMesh(LoadModel(kData + "/models/gltf/" + name), reference, name);
  }
  const Bounds b = ComputeBounds(reference);
  EXPECT_EQ(b.lo.z, -0.25f);  // a sparse value
  EXPECT_EQ(b.hi.x, 3.0f);    // the accessor made of sparse values only
}

// nodes.glb: scene 1 (the default) of two, with two roots: three instances of the cube
// (one mirrored) and two of the tetrahedron; the decoy node of scene 0 is not read.
TEST(GltfReader, DefaultSceneAndInstances) {
  const Mesh m = LoadModel(kData + "/models/gltf/nodes.glb");
  EXPECT_EQ(m.TriangleCount(), 3u * 12 + 2u * 4);
  for (size_t threads : {1, 2, 8}) {
    tbb::global_control control(tbb::global_control::max_allowed_parallelism, threads);
    ExpectSameMesh(LoadModel(kData + "/models/gltf/nodes.glb"), m, "threads " + std::to_string(threads));
  }
}

// The budget counts triangles as assimp does: after a triangle with an index out of
// range is dropped (modes.gltf: 23 in the file, 22 kept), every instance counted.
TEST(GltfReader, TriangleBudgetCountsWhatIsKept) {
  const std::string path = kData + "/models/gltf/modes.gltf";
  LoadOptions options;
  options.max_triangles = 22;
  EXPECT_EQ(LoadModel(path, options).TriangleCount(), 22u);
  options.max_triangles = 21;
  const std::string message = path + ": model has 22 triangles, more than the limit of 21";
  EXPECT_EQ(Attempt([&] { return LoadModel(path, options); }).error, message);
  EXPECT_EQ(Attempt([&] { return detail::LoadModelWithAssimp(path, options); }).error, message);
  options.max_triangles = 43;
  EXPECT_EQ(Attempt([&] { return LoadModel(kData + "/models/gltf/nodes.glb", options); }).error,
            kData + "/models/gltf/nodes.glb: model has 44 triangles, more than the limit of 43");
}

// A GLB written here: a wavy grid of 300 x 300 vertices, every vertex listed twice (the
// copy with -0 where the original has +0) in a shuffled order, the triangles using
// either copy at random, under two nodes (one mirrored). Big enough for many of the
// weld's buckets and for several pieces of the parallel loops.
std::string WriteShuffledGridGlb(const std::string& name, bool normals) {
  const int n = 300;
  const size_t grid = size_t{n} * n;
  std::mt19937 rng(5);
  std::vector<uint32_t> slot(2 * grid);  // vertex (grid point + copy * grid) -> its place in the file
  std::iota(slot.begin(), slot.end(), 0u);
  std::shuffle(slot.begin(), slot.end(), rng);
  std::vector<float> vertices(2 * grid * (normals ? 6 : 3));
  const size_t stride = normals ? 6 : 3;
  for (size_t v = 0; v < 2 * grid; ++v) {
    const size_t g = v % grid;
    const bool copy = v >= grid;
    const float i = float(g % n), j = float(g / n);
    const float y = 0.25f * std::sin(0.05f * i) * std::cos(0.07f * j);
    float* out = &vertices[slot[v] * stride];
    out[0] = g % n == 0 && copy ? -0.0f : 0.01f * i;
    out[1] = y;
    out[2] = g / n == 0 && copy ? -0.0f : 0.01f * j;
    if (normals) {
      const Vec3 nrm = Normalize(Vec3(-0.3f * std::cos(0.05f * i), 1.0f, 0.2f * std::sin(0.07f * j)));
      out[3] = nrm.x, out[4] = nrm.y, out[5] = nrm.z;
    }
  }
  std::vector<uint32_t> indices;
  auto corner = [&](int i, int j) { return slot[size_t(j) * n + i + (rng() % 2) * grid]; };
  for (int j = 0; j + 1 < n; ++j) {
    for (int i = 0; i + 1 < n; ++i) {
      indices.insert(indices.end(), {corner(i, j), corner(i, j + 1), corner(i + 1, j)});
      indices.insert(indices.end(), {corner(i + 1, j), corner(i, j + 1), corner(i + 1, j + 1)});
    }
  }
  const size_t vertexBytes = vertices.size() * 4, indexBytes = indices.size() * 4;
  std::string json = R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0, 1]}],)"
                     R"("nodes": [{"mesh": 0}, {"mesh": 0, "scale": [-1, 1, 1], "translation": [0, 1, 0]}],)"
                     R"("meshes": [{"primitives": [{"attributes": {"POSITION": 0)" +
                     std::string(normals ? R"(, "NORMAL": 2)" : "") + R"(}, "indices": 1}]}],)" +
                     R"("buffers": [{"byteLength": )" + std::to_string(vertexBytes + indexBytes) + "}]," +
                     R"("bufferViews": [{"buffer": 0, "byteLength": )" + std::to_string(vertexBytes) +
                     R"(, "byteStride": )" + std::to_string(stride * 4) + "}," + R"({"buffer": 0, "byteOffset": )" +
                     std::to_string(vertexBytes) + R"(, "byteLength": )" + std::to_string(indexBytes) + "}]," +
                     R"("accessors": [{"bufferView": 0, "componentType": 5126, "count": )" + std::to_string(2 * grid) +
                     R"(, "type": "VEC3"},)" + R"({"bufferView": 1, "componentType": 5125, "count": )" +
                     std::to_string(indices.size()) + R"(, "type": "SCALAR"},)" +
                     R"({"bufferView": 0, "byteOffset": 12, "componentType": 5126, "count": )" +
                     std::to_string(2 * grid) + R"(, "type": "VEC3"}]})";
  while (json.size() % 4 != 0) json += ' ';
  const uint32_t binLength = static_cast<uint32_t>(vertexBytes + indexBytes);
  const uint32_t total = static_cast<uint32_t>(12 + 8 + json.size() + 8 + binLength);
  const std::string path = std::string(FASTSHADE_TEST_OUT) + "/" + name;
  std::ofstream out(path, std::ios::binary);
  auto u32 = [&](uint32_t v) { out.write(reinterpret_cast<const char*>(&v), 4); };
  out.write("glTF", 4);
  u32(2);
  u32(total);
  u32(static_cast<uint32_t>(json.size()));
  out.write("JSON", 4);
  out.write(json.data(), static_cast<std::streamsize>(json.size()));
  u32(binLength);
  out.write("BIN\0", 4);
  out.write(reinterpret_cast<const char*>(vertices.data()), static_cast<std::streamsize>(vertexBytes));
  out.write(reinterpret_cast<const char*>(indices.data()), static_cast<std::streamsize>(indexBytes));
  return path;
}

TEST(GltfReader, ShuffledDuplicatedVerticesWeldAsAssimpAtAnyThreadCount) {
  for (bool normals : {true, false}) {
    const std::string path = WriteShuffledGridGlb(normals ? "grid_normals.glb" : "grid.glb", normals);
    for (float crease : {180.0f, 30.0f}) {
      LoadOptions options;
      options.crease_angle_deg = crease;
      const std::string what = path + " crease " + std::to_string(int(crease));
      Mesh reference;
      {
        tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
        reference = LoadModel(path, options);
      }
      EXPECT_EQ(reference.TriangleCount(), 2u * 2 * 299 * 299);
      // Welded: each grid point once per instance (the mirrored one's too).
      if (normals) {
        EXPECT_EQ(reference.positions.size(), 2u * 300 * 300);
      }
      ExpectSameMesh(reference, detail::LoadModelWithAssimp(path, options), what);
      for (size_t threads : {2, 3, 8}) {
        tbb::global_control control(tbb::global_control::max_allowed_parallelism, threads);
        ExpectSameMesh(LoadModel(path, options), reference, what + " threads " + std::to_string(threads));
      }
    }
  }
}

// --- files written here: what is not glTF 2, and what is broken ------------------------

std::string WriteFile(const std::string& name, const std::string& text) {
  const std::string path = std::string(FASTSHADE_TEST_OUT) + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// One triangle (three float positions, 36 bytes) in a data URI, with `accessors`,
// `bufferViews`, `nodes` and `primitive` spliced in.
std::string OneTriangle(
    const std::string& primitive = R"({"attributes": {"POSITION": 0}})",
    const std::string& accessors = R"([{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"}])",
    const std::string& nodes = R"([{"mesh": 0}])",
    const std::string& bufferViews = R"([{"buffer": 0, "byteLength": 36}])") {
  return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": )" + nodes +
         R"(, "meshes": [{"primitives": [)" + primitive + R"(]}], "accessors": )" + accessors + R"(, "bufferViews": )" +
         bufferViews +
         R"(, "buffers": [{"byteLength": 36, "uri": "data:application/octet-stream;base64,)"
         R"(AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}]})";
}

TEST(GltfReader, HandsWhatIsNotGltf2ToAssimp) {
  EXPECT_TRUE(detail::LoadGltf(WriteFile("v2.gltf", OneTriangle()), {}).has_value());
  std::string v1 = OneTriangle();
  v1.replace(v1.find("2.0"), 3, "1.0");
  EXPECT_FALSE(detail::LoadGltf(WriteFile("v1.gltf", v1), {}).has_value());
  std::string none = OneTriangle();
  none.replace(none.find(R"({"version": "2.0"})"), 18, "{}");
  EXPECT_FALSE(detail::LoadGltf(WriteFile("noversion.gltf", none), {}).has_value());
}

TEST(GltfReader, BrokenStructureIsOneLine) {
  struct Case {
    const char* name;
    std::string text;
    const char* problem;
  };
  const std::string accessor = R"({"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3")";
  const std::vector<Case> cases = {
      {"two_parents.gltf",
       OneTriangle(R"({"attributes": {"POSITION": 0}})", "[" + accessor + "}]",
                   R"([{"children": [1, 2]}, {"children": [2]}, {"mesh": 0}])"),
       "glTF node 2 is reached twice from scene 0 (a node has one parent at most)"},
      {"cycle.gltf",
       OneTriangle(R"({"attributes": {"POSITION": 0}})", "[" + accessor + "}]",
                   R"([{"children": [1]}, {"children": [0], "mesh": 0}])"),
       "glTF node 0 is reached twice from scene 0 (a node has one parent at most)"},
      // assimp 5.2.5 reads past its copy of the buffer on this one (the overflow of the
      // hostile file, on a POSITION).
      {"offset_past_view.gltf",
       OneTriangle(R"({"attributes": {"POSITION": 0}})", "[" + accessor + R"(, "byteOffset": 4}])"),
       "glTF accessor 0 (3 elements of 12 bytes, 12 apart, from byte 4) does not fit in bufferView 0 (36 bytes)"},
      {"stride_past_view.gltf",
       OneTriangle(R"({"attributes": {"POSITION": 0}})", "[" + accessor + "}]", R"([{"mesh": 0}])",
                   R"([{"buffer": 0, "byteLength": 36, "byteStride": 16}])"),
       "glTF accessor 0 (3 elements of 12 bytes, 16 apart, from byte 0) does not fit in bufferView 0 (36 bytes)"},
      {"huge_count.gltf",
       OneTriangle(R"({"attributes": {"POSITION": 0}})",
                   R"([{"bufferView": 0, "componentType": 5126, "count": 1537228672809129302, "type": "VEC3"}])"),
       "glTF accessor 0 (1537228672809129302 elements of 12 bytes, 12 apart, from byte 0) does not fit in "
       "bufferView 0 (36 bytes)"},
      {"view_past_buffer.gltf",
       OneTriangle(R"({"attributes": {"POSITION": 0}})", "[" + accessor + "}]", R"([{"mesh": 0}])",
                   R"([{"buffer": 0, "byteOffset": 8, "byteLength": 36}])"),
       "glTF bufferView 0 (36 bytes from byte 8) does not fit in buffer 0 (36 bytes)"},
      {"sparse_out_of_range.gltf",
       OneTriangle(
           R"({"attributes": {"POSITION": 0}})",
           "[" + accessor +
               R"(, "sparse": {"count": 1, "indices": {"bufferView": 0, "byteOffset": 12, "componentType": 5125}, )"
               R"("values": {"bufferView": 0, "byteOffset": 24}}}])"),
       // The index is the bits of 1.0f, the view's fourth word.
       "glTF accessor 0 sparse indices include 1065353216, out of range (count 3)"},
      {"short_strip.gltf",
       OneTriangle(R"({"attributes": {"POSITION": 0}, "mode": 5})",
                   R"([{"bufferView": 0, "componentType": 5126, "count": 2, "type": "VEC3"}])"),
       "glTF mesh 0 primitive 0 is a triangle strip of 2 vertices"},
      {"two_vertices.gltf",
       OneTriangle(R"({"attributes": {"POSITION": 0}})",
                   R"([{"bufferView": 0, "componentType": 5126, "count": 2, "type": "VEC3"}])"),
       "glTF mesh 0 primitive 0 has no triangles (2 vertices)"},
      {"float_indices.gltf",
       OneTriangle(R"({"attributes": {"POSITION": 0}, "indices": 1})",
                   "[" + accessor + R"(}, {"bufferView": 0, "componentType": 5126, "count": 3, "type": "SCALAR"}])"),
       "glTF mesh 0 primitive 0 has indices that are not of an unsigned integer type"},
      {"vec2_positions.gltf",
       OneTriangle(R"({"attributes": {"POSITION": 0}})",
                   R"([{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC2"}])"),
       "glTF mesh 0 primitive 0 has POSITION of type VEC2, not VEC3"},
      {"mesh_out_of_range.gltf",
       OneTriangle(R"({"attributes": {"POSITION": 0}})", "[" + accessor + "}]", R"([{"mesh": 5}])"),
       "glTF node 0 names mesh 5, the file has 1"},
  };
  for (const Case& c : cases) {
    const std::string path = WriteFile(c.name, c.text);
    EXPECT_EQ(Attempt([&] { return LoadModel(path); }).error, path + ": " + c.problem);
  }
}

}  // namespace
}  // namespace fastshade
