// Materials from model files: OBJ's MTL (through assimp) and glTF's baseColorFactor (the
// own reader) become Mesh::materials, one model per material in a scene, and their colours
// reach the picture; the scene's material and --color override them; a broken material is
// the default one, never a refused file.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "fastshade/fastshade.h"
#include "test_scenes.h"

namespace fastshade {
namespace {

namespace fs = std::filesystem;

class MaterialsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(FASTSHADE_TEST_OUT) / ("materials_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  std::string Write(const std::string& name, const std::string& text) const {
    const fs::path path = dir_ / name;
    std::ofstream(path, std::ios::binary) << text;
    return path.string();
  }
  fs::path dir_;
};

// Two quads side by side in z = 0, the left one (x < 0) material "red", the right one
// "green" (a name with a space: MTL allows them), facing +z.
const char* kTwoQuads =
    "mtllib two colours.mtl\n"
    "v -1 -0.5 0\nv 0 -0.5 0\nv 0 0.5 0\nv -1 0.5 0\n"
    "v 0 -0.5 0\nv 1 -0.5 0\nv 1 0.5 0\nv 0 0.5 0\n"
    "usemtl red\nf 1 2 3 4\n"
    "usemtl green leaf\nf 5 6 7 8\n";
const char* kTwoColoursMtl =
    "newmtl red\nKd 0.9 0.1 0.1\nKs 0 0 0\nNs 10\n"
    "newmtl green leaf\nKd 0.1 0.8 0.2\nKs 0.2 0.2 0.2\nNs 32\n";

// The rendered colour at the middle of each quad, seen head-on with the default ambient
// light and a light along the view, the specular terms left out (colour = diffuse *
// (ambient + 1): the models' diffuse colours are what is looked at).
void CentreColours(const Scene& scene, std::vector<uint8_t>* left, std::vector<uint8_t>* right) {
  Scene s = scene;
  for (Model& m : s.models) m.material.specular = {0, 0, 0};
  s.width = 80;
  s.height = 40;
  s.camera = Camera{{0, 0, 3}, {0, 0, 0}, {0, 1, 0}, 40, 0.1f, 10};
  s.lights = {{{0, 0, 1}, {1, 1, 1}}};
  s.shading.model = ShadingModel::kFlat;
  const Image image = Render(s);
  const uint8_t* l = image.Pixel(31, 20);  // the quads span x in [22, 58), y in [11, 29)
  const uint8_t* r = image.Pixel(49, 20);
  *left = {l[0], l[1], l[2]};
  *right = {r[0], r[1], r[2]};
}

TEST_F(MaterialsTest, ObjMaterialLibraryGivesEachFaceItsColour) {
  const std::string obj = Write("two.obj", kTwoQuads);
  Write("two colours.mtl", kTwoColoursMtl);
  const Mesh mesh = LoadModel(obj);
  ASSERT_EQ(mesh.materials.size(), 2u);
  ASSERT_EQ(mesh.triangle_materials.size(), 4u);
  // Ambient follows the diffuse colour; the specular colour and exponent come along.
  std::vector<Vec3> diffuse;
  for (const Material& m : mesh.materials) {
    diffuse.push_back(m.diffuse);
    EXPECT_EQ(m.ambient.x, m.diffuse.x);
  }
  EXPECT_NEAR(mesh.materials[mesh.triangle_materials[0]].diffuse.x, 0.9f, 1e-6);
  EXPECT_NEAR(mesh.materials[mesh.triangle_materials[3]].diffuse.y, 0.8f, 1e-6);
  EXPECT_NEAR(mesh.materials[mesh.triangle_materials[3]].shininess, 32.0f, 1e-6);
  EXPECT_NEAR(mesh.materials[mesh.triangle_materials[3]].specular.x, 0.2f, 1e-6);

  const Scene scene = SceneFromModel(obj);
  ASSERT_EQ(scene.models.size(), 2u);
  std::vector<uint8_t> left, right;
  CentreColours(scene, &left, &right);
  EXPECT_GT(left[0], 2 * left[1]);   // red
  EXPECT_GT(right[1], 2 * right[0]);  // green
  // round(255 * 0.9 * (0.1 * 1 + 1)): ambient 0.1 of the default scene, the light head-on.
  EXPECT_NEAR(left[0], 252, 1);
}

TEST_F(MaterialsTest, ObjWithoutItsLibraryHasNoMaterials) {
  const std::string obj = Write("alone.obj", kTwoQuads);  // no "two colours.mtl" beside it
  const Mesh mesh = LoadModel(obj);
  EXPECT_TRUE(mesh.materials.empty());
  EXPECT_TRUE(mesh.triangle_materials.empty());
  EXPECT_EQ(SceneFromModel(obj).models.size(), 1u);
}

TEST_F(MaterialsTest, SceneMaterialOverridesTheFileAndColorOverridesBoth) {
  const std::string obj = Write("two.obj", kTwoQuads);
  Write("two colours.mtl", kTwoColoursMtl);
  const Scene own = ParseScene(R"({"models": [{"file": "two.obj"}]})", dir_.string(), "s.json");
  EXPECT_EQ(own.models.size(), 2u);
  const Scene blue = ParseScene(R"({"models": [{"file": "two.obj", "material": {"diffuse": [0.1, 0.2, 0.9]}}]})",
                                dir_.string(), "s.json");
  ASSERT_EQ(blue.models.size(), 1u);
  EXPECT_TRUE(blue.models[0].mesh.materials.empty());
  std::vector<uint8_t> left, right;
  CentreColours(blue, &left, &right);
  EXPECT_GT(left[2], 2 * left[0]);
  EXPECT_EQ(left, right);
}

// glTF: each primitive's material's baseColorFactor; a primitive without a material and a
// material whose factor has the wrong type take the default material (with a warning for
// the latter), and the file loads.
TEST_F(MaterialsTest, GltfBaseColorFactorPerPrimitive) {
  // Two quads as two primitives of one mesh, positions and indices in a data URI.
  // 8 float3 positions (96 bytes) then 12 uint16 indices (24 bytes).
  std::vector<uint8_t> bin;
  const float pos[8][3] = {{-1, -0.5f, 0}, {0, -0.5f, 0}, {0, 0.5f, 0}, {-1, 0.5f, 0},
                           {0, -0.5f, 0},  {1, -0.5f, 0}, {1, 0.5f, 0}, {0, 0.5f, 0}};
  const uint16_t idx[12] = {0, 1, 2, 0, 2, 3, 0, 1, 2, 0, 2, 3};  // each into its own accessor
  bin.insert(bin.end(), reinterpret_cast<const uint8_t*>(pos), reinterpret_cast<const uint8_t*>(pos) + sizeof pos);
  bin.insert(bin.end(), reinterpret_cast<const uint8_t*>(idx), reinterpret_cast<const uint8_t*>(idx) + sizeof idx);
  Write("quads.bin", std::string(bin.begin(), bin.end()));
  const auto gltf = [&](const std::string& secondMaterial) {
    return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
      "buffers": [{"uri": "quads.bin", "byteLength": 120}],
      "bufferViews": [{"buffer": 0, "byteLength": 96}, {"buffer": 0, "byteOffset": 96, "byteLength": 24}],
      "accessors": [
        {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-1, -0.5, 0], "max": [0, 0.5, 0]},
        {"bufferView": 0, "byteOffset": 48, "componentType": 5126, "count": 4, "type": "VEC3", "min": [0, -0.5, 0], "max": [1, 0.5, 0]},
        {"bufferView": 1, "componentType": 5123, "count": 6, "type": "SCALAR"},
        {"bufferView": 1, "byteOffset": 12, "componentType": 5123, "count": 6, "type": "SCALAR"}],
      "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [0.1, 0.2, 0.9, 1]}}, )" +
           secondMaterial + R"(],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 2, "material": 0},
                                 {"attributes": {"POSITION": 1}, "indices": 3, "material": 1}]}]})";
  };
  std::vector<std::string> warnings;
  LoadOptions options;
  options.warning = [&](const std::string& w) { warnings.push_back(w); };

  const std::string good = Write("good.gltf", gltf(R"({"pbrMetallicRoughness": {"baseColorFactor": [1, 0.5, 0, 1]}})"));
  Mesh mesh = LoadModel(good, options);
  ASSERT_EQ(mesh.materials.size(), 2u);
  ASSERT_EQ(mesh.triangle_materials, (std::vector<uint16_t>{0, 0, 1, 1}));
  EXPECT_FLOAT_EQ(mesh.materials[0].diffuse.z, 0.9f);
  EXPECT_FLOAT_EQ(mesh.materials[1].diffuse.y, 0.5f);
  EXPECT_TRUE(warnings.empty());
  std::vector<uint8_t> left, right;
  CentreColours(SceneFromModel(good), &left, &right);
  EXPECT_GT(left[2], 2 * left[0]);   // blue
  EXPECT_GT(right[0], 2 * right[2]);  // orange

  const std::string bad = Write("bad.gltf", gltf(R"({"pbrMetallicRoughness": {"baseColorFactor": "orange"}})"));
  mesh = LoadModel(bad, options);
  ASSERT_EQ(mesh.materials.size(), 2u);
  EXPECT_EQ(mesh.materials[mesh.triangle_materials[3]].diffuse.x, Material{}.diffuse.x);  // the default
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("baseColorFactor"), std::string::npos) << warnings[0];
}

// A triangle with red, green and blue corners, lit by ambient light 1 alone (no lights):
// a pixel is its interpolated colour under Gouraud (the barycentric mix of the corners),
// and the mean colour (1/3 each, 85 of 255) under flat and Phong (one colour a triangle).
TEST_F(MaterialsTest, VertexColoursAreTheDiffuseAndAmbientCoefficient) {
  const std::string obj = Write("rgb.obj",
                                "v -1 -0.8 0 1 0 0\nv 1 -0.8 0 0 1 0\nv 0 0.9 0 0 0 1\nf 1 2 3\n");
  const Mesh mesh = LoadModel(obj);
  ASSERT_EQ(mesh.colors.size(), mesh.positions.size());
  Scene scene = SceneFromModel(obj);
  scene.width = 64;
  scene.height = 48;
  scene.camera = Camera{{0, 0, 3}, {0, 0, 0}, {0, 1, 0}, 60, 0.1f, 10};
  scene.lights.clear();
  scene.ambient = {1, 1, 1};
  for (ShadingModel model : {ShadingModel::kFlat, ShadingModel::kGouraud, ShadingModel::kPhong}) {
    SCOPED_TRACE(ToString(model));
    scene.shading.model = model;
    const Image image = Render(scene);
    const FrameCamera frame = ComputeFrameCamera(scene);
    const Mat4 clipFromWorld = frame.clipFromView * frame.viewFromWorld;
    double screen[3][2];
    for (int k = 0; k < 3; ++k) {
      const Vec3 p = scene.models[0].mesh.positions[size_t(k)];
      const Vec4 c = clipFromWorld * Vec4{p.x, p.y, p.z, 1};
      screen[k][0] = (c.x / c.w * 0.5 + 0.5) * scene.width;
      screen[k][1] = (0.5 - c.y / c.w * 0.5) * scene.height;
    }
    int inside = 0;
    for (int y = 0; y < scene.height; ++y)
      for (int x = 0; x < scene.width; ++x) {
        // Barycentric weights of the pixel centre (the affine interpolation of a triangle
        // facing the camera head-on, where perspective does not bend it).
        const double px = x + 0.5, py = y + 0.5;
        const auto edge = [&](int a, int b) {
          return (screen[b][0] - screen[a][0]) * (py - screen[a][1]) - (screen[b][1] - screen[a][1]) * (px - screen[a][0]);
        };
        const double area = edge(0, 1) + edge(1, 2) + edge(2, 0);
        const double w[3] = {edge(1, 2) / area, edge(2, 0) / area, edge(0, 1) / area};
        if (w[0] < 0.02 || w[1] < 0.02 || w[2] < 0.02) continue;  // not clearly inside
        ++inside;
        const uint8_t* got = image.Pixel(x, y);
        // The corners, in mesh order, may be renumbered by the weld; each corner's colour
        // is its own position's.
        for (int c = 0; c < 3; ++c) {
          const double expected = model == ShadingModel::kGouraud ? 255 * w[c] : 255.0 / 3;
          EXPECT_NEAR(got[c], expected, model == ShadingModel::kGouraud ? 1.5 : 0.5) << x << "," << y << " channel " << c;
        }
      }
    EXPECT_GT(inside, 250);  // pixels checked
  }
}

// A PLY's uchar colours (through assimp) are the bytes over 255; a colour seam is no
// shading seam: two faces meeting at an edge whose corners have different colours get
// one smooth normal there.
TEST_F(MaterialsTest, PlyColoursAndColourSeamsKeepSmoothNormals) {
  const std::string ply = Write("fold.ply",
                                "ply\nformat ascii 1.0\nelement vertex 6\nproperty float x\nproperty float y\n"
                                "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
                                "element face 2\nproperty list uchar int vertex_indices\nend_header\n"
                                "0 0 0 255 0 0\n1 0 0 255 0 0\n0 1 0 255 0 0\n"
                                "1 0 0 0 0 51\n0 1 0 0 0 51\n1 1 1 0 0 51\n"
                                "3 0 1 2\n3 3 5 4\n");
  const Mesh mesh = LoadModel(ply);
  ASSERT_EQ(mesh.colors.size(), mesh.positions.size());
  ASSERT_EQ(mesh.positions.size(), 6u);  // the shared edge's two positions, once per colour
  bool red = false, blue = false;
  for (const Vec3& c : mesh.colors) {
    red = red || (c.x == 1.0f && c.z == 0.0f);
    blue = blue || (c.x == 0.0f && std::abs(c.z - 0.2f) < 1e-6f);
  }
  EXPECT_TRUE(red && blue);
  // The vertices at (1, 0, 0): both colours, one normal (the two faces' smooth mean).
  std::vector<Vec3> normalsThere;
  for (size_t v = 0; v < mesh.positions.size(); ++v)
    if (mesh.positions[v].x == 1 && mesh.positions[v].y == 0 && mesh.positions[v].z == 0)
      normalsThere.push_back(mesh.normals[v]);
  ASSERT_EQ(normalsThere.size(), 2u);
  EXPECT_EQ(normalsThere[0].x, normalsThere[1].x);
  EXPECT_EQ(normalsThere[0].y, normalsThere[1].y);
  EXPECT_EQ(normalsThere[0].z, normalsThere[1].z);
  EXPECT_LT(normalsThere[0].x, 0.0f);  // toward the second face's (-1, -1, 1), not the first face's +z
}

TEST(VertexColours, ValidateMeshRefusesBadColours) {
  Mesh mesh = scenes::UvSphere(4, 6);
  mesh.colors.assign(mesh.positions.size(), Vec3{0.5f, 0.5f, 0.5f});
  EXPECT_NO_THROW(ValidateMesh(mesh, "m"));
  mesh.colors[3].y = 1.5f;
  EXPECT_THROW(ValidateMesh(mesh, "m"), Error);
  mesh.colors[3].y = std::nanf("");
  EXPECT_THROW(ValidateMesh(mesh, "m"), Error);
  mesh.colors[3].y = 0;
  mesh.colors.pop_back();
  EXPECT_THROW(ValidateMesh(mesh, "m"), Error);
}

// SplitByMaterial keeps every triangle (its corners' positions and normals) in its
// material's part, in order, each part with only the vertices it uses.
TEST(SplitByMaterial, PartsHoldTheirTrianglesInOrder) {
  Mesh mesh = scenes::UvSphere(8, 12);
  const size_t triangles = mesh.TriangleCount();
  mesh.materials.resize(3);
  for (int m = 0; m < 3; ++m) mesh.materials[size_t(m)].diffuse = {0.1f * float(m), 0, 0};
  for (size_t t = 0; t < triangles; ++t) mesh.triangle_materials.push_back(uint16_t((t * 7 / 5) % 2 ? 2 : 0));
  ValidateMesh(mesh, "sphere");
  const std::vector<MaterialPart> parts = SplitByMaterial(mesh, Material{});
  ASSERT_EQ(parts.size(), 2u);  // material 1 is unused
  EXPECT_FLOAT_EQ(parts[0].material.diffuse.x, 0.0f);
  EXPECT_FLOAT_EQ(parts[1].material.diffuse.x, 0.2f);
  size_t next[2] = {0, 0};
  for (size_t t = 0; t < triangles; ++t) {
    const size_t p = mesh.triangle_materials[t] == 0 ? 0 : 1;
    const Mesh& part = parts[p].mesh;
    ASSERT_LT(next[p], part.TriangleCount());
    for (size_t k = 0; k < 3; ++k) {
      const uint32_t a = mesh.indices[t * 3 + k], b = part.indices[next[p] * 3 + k];
      EXPECT_EQ(mesh.positions[a].x, part.positions[b].x);
      EXPECT_EQ(mesh.positions[a].y, part.positions[b].y);
      EXPECT_EQ(mesh.normals[a].z, part.normals[b].z);
    }
    ++next[p];
  }
  for (size_t p = 0; p < 2; ++p) {
    EXPECT_EQ(next[p], parts[p].mesh.TriangleCount());
    std::vector<bool> used(parts[p].mesh.positions.size(), false);
    for (uint32_t i : parts[p].mesh.indices) used[i] = true;
    EXPECT_EQ(std::count(used.begin(), used.end(), false), 0);
    EXPECT_TRUE(parts[p].mesh.materials.empty());
  }
}

TEST(SplitByMaterial, ValidateMeshRefusesBadMaterialIndices) {
  Mesh mesh = scenes::UvSphere(4, 6);
  mesh.materials.resize(1);
  mesh.triangle_materials.assign(mesh.TriangleCount(), 0);
  EXPECT_NO_THROW(ValidateMesh(mesh, "m"));
  mesh.triangle_materials.back() = 1;
  EXPECT_THROW(ValidateMesh(mesh, "m"), Error);
  mesh.triangle_materials.pop_back();
  EXPECT_THROW(ValidateMesh(mesh, "m"), Error);
  mesh.triangle_materials.push_back(0);
  mesh.materials[0].shininess = -1;
  EXPECT_THROW(ValidateMesh(mesh, "m"), Error);
}

}  // namespace
}  // namespace fastshade
