// The formats without a reader of fastshade's own (assimp reads them, io/assimp_formats.cc)
// and what real exporters write: the list of extensions, tiny files of a few formats
// through LoadModel, glTF 1.0, byte order marks, a material that cannot be read (a warning,
// not a refusal), and the scene of an open mesh seen from behind. The files are
// written by tests/data/models/make_other_formats.py.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "fastshade/fastshade.h"
#include "io/model_reader.h"

namespace fastshade {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;

std::string Other(const std::string& name) {
  return std::string(FASTSHADE_TEST_DATA) + "/models/other/" + name;
}

std::string LoadError(const std::string& path) {
  try {
    LoadModel(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

void ExpectUnitCube(const Mesh& mesh) {
  EXPECT_EQ(mesh.TriangleCount(), 12u);
  const Bounds b = ComputeBounds(mesh);
  ASSERT_FALSE(b.Empty());
  for (const float lo : {b.lo.x, b.lo.y, b.lo.z}) EXPECT_NEAR(lo, -0.5f, 1e-6f);
  for (const float hi : {b.hi.x, b.hi.y, b.hi.z}) EXPECT_NEAR(hi, 0.5f, 1e-6f);
  EXPECT_EQ(mesh.normals.size(), mesh.positions.size());
}

TEST(ModelFormats, ListsTheOwnReadersFirstThenAssimpsFormats) {
  const std::vector<ModelFormat> formats = ModelFormats();
  auto readerOf = [&](const std::string& ext) {
    const auto it = std::find_if(formats.begin(), formats.end(),
                                 [&](const ModelFormat& f) { return f.extension == ext; });
    EXPECT_NE(it, formats.end()) << ext << " is not listed";
    return it == formats.end() ? ModelFormat::Reader::kAssimp : it->reader;
  };
  for (const std::string ext : {".obj", ".ply", ".stl", ".gltf", ".glb"}) {
    EXPECT_EQ(readerOf(ext), ModelFormat::Reader::kOwn) << ext;
  }
  for (const std::string ext : {".fbx", ".dae", ".3ds", ".off", ".blend", ".x"}) {
    EXPECT_EQ(readerOf(ext), ModelFormat::Reader::kAssimp) << ext;
  }
  std::set<std::string> seen;
  bool ownDone = false;
  for (const ModelFormat& f : formats) {
    EXPECT_TRUE(seen.insert(f.extension).second) << f.extension << " is listed twice";
    EXPECT_THAT(f.extension, StartsWith("."));
    EXPECT_EQ(f.extension, [s = f.extension]() mutable {
      for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
      return s;
    }());
    if (f.reader == ModelFormat::Reader::kAssimp) ownDone = true;
    EXPECT_FALSE(ownDone && f.reader == ModelFormat::Reader::kOwn) << f.extension;
  }
  EXPECT_THAT(AssimpVersion(), ::testing::MatchesRegex("[0-9]+\\.[0-9]+\\.[0-9]+"));
}

TEST(OtherFormats, OffCube) { ExpectUnitCube(LoadModel(Other("cube.off"))); }
TEST(OtherFormats, ThreeDsCube) { ExpectUnitCube(LoadModel(Other("cube.3ds"))); }
TEST(OtherFormats, ColladaCube) { ExpectUnitCube(LoadModel(Other("cube.dae"))); }

TEST(OtherFormats, ExtensionIsCaseInsensitive) {
  const fs::path upper = fs::path(FASTSHADE_TEST_OUT) / "CUBE.DAE";
  fs::copy_file(Other("cube.dae"), upper, fs::copy_options::overwrite_existing);
  ExpectUnitCube(LoadModel(upper.string()));
}

// What an exporter on Windows may write: the same text behind a UTF-8 byte order mark,
// or as UTF-16.
TEST(OtherFormats, ColladaWithByteOrderMarks) {
  ExpectUnitCube(LoadModel(Other("cube_bom.dae")));
  ExpectUnitCube(LoadModel(Other("cube_utf16.dae")));
}

TEST(OtherFormats, GltfOneGoesToAssimp) { ExpectUnitCube(LoadModel(Other("cube_gltf1.gltf"))); }

// A glTF 1.0 buffer outside the model's directory is refused as in glTF 2, before assimp
// would read it.
TEST(OtherFormats, GltfOneBufferOutsideTheDirectoryIsRefused) {
  EXPECT_THAT(LoadError(Other("gltf1_outside_buffer.gltf")),
              HasSubstr("buffer uri '/etc/passwd' points outside the model's directory"));
}

// assimp's post-processing refused the whole file for the empty solid's mesh.
TEST(OtherFormats, AsciiStlWithAnEmptySolid) {
  const Mesh mesh = LoadModel(Other("triangle_empty_solid.stl"));
  EXPECT_EQ(mesh.TriangleCount(), 1u);
}

TEST(OtherFormats, LinesOnlyIsRefusedSayingSo) {
  const std::string path = Other("lines_only.off");
  const std::string error = LoadError(path);
  EXPECT_THAT(error, StartsWith(path + ": "));
  EXPECT_THAT(error, HasSubstr("only points or lines"));
}

TEST(OtherFormats, UnknownExtensionNamesTheList) {
  const fs::path unknown = fs::path(FASTSHADE_TEST_OUT) / "model.nosuchformat";
  fs::copy_file(Other("cube.off"), unknown, fs::copy_options::overwrite_existing);
  const std::string error = LoadError(unknown.string());
  EXPECT_THAT(error, HasSubstr("unknown model format '.nosuchformat'"));
  EXPECT_THAT(error, HasSubstr("fastshade formats"));
}

TEST(OtherFormats, EmptyFileIsRefused) {
  const fs::path empty = fs::path(FASTSHADE_TEST_OUT) / "empty.dae";
  { std::ofstream(empty.string()); }
  EXPECT_THAT(LoadError(empty.string()), HasSubstr("empty file"));
}

// What an importer may open besides the model: regular files beside it or below, not a
// path outside its directory, not a device, not a directory.
TEST(OtherFormats, AssimpOpensOnlyRegularFilesBesideTheModel) {
  const std::string model = Other("cube.dae");
  EXPECT_TRUE(detail::AssimpMayOpen(model, model));
  EXPECT_TRUE(detail::AssimpMayOpen(model, Other("cube.off")));
  EXPECT_TRUE(detail::AssimpMayOpen(model, Other("./cube.off")));
  EXPECT_FALSE(detail::AssimpMayOpen(model, Other("../cube.obj")));
  EXPECT_FALSE(detail::AssimpMayOpen(model, "/etc/passwd"));
  EXPECT_FALSE(detail::AssimpMayOpen(model, "/dev/zero"));
  EXPECT_FALSE(detail::AssimpMayOpen(model, Other(".")));
  EXPECT_FALSE(detail::AssimpMayOpen(model, Other("missing.bin")));
}

// assimp's OFF importer reserves memory for the header's counts before it reads a line;
// a header claiming more than the file can hold is refused first (assimp-testmodels'
// invalid/OutOfMemory.off claims 353 billion vertices).
TEST(OtherFormats, OffHeaderClaimBeyondTheFileIsRefused) {
  const fs::path huge = fs::path(FASTSHADE_TEST_OUT) / "huge_claim.off";
  {
    std::ofstream out(huge.string());
    out << "OFF\n# a comment\n3535235358 6 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  }
  const std::string error = LoadError(huge.string());
  EXPECT_THAT(error, StartsWith(huge.string() + ": truncated OFF: header claims 3535235358 vertices"));
}

// assimp's glTF 2 importer refuses the whole file for a string where a normal texture's
// scale is due; the mesh does not need the material, so it loads, with one warning.
TEST(OtherFormats, UnreadableMaterialIsAWarning) {
  const std::string path = Other("cube_bad_material.gltf");
  std::vector<std::string> warnings;
  LoadOptions options;
  options.warning = [&](const std::string& message) { warnings.push_back(message); };
  ExpectUnitCube(LoadModel(path, options));
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_THAT(warnings[0], StartsWith(path + ": glTF material 0"));
  EXPECT_THAT(warnings[0], HasSubstr("'normalTexture.scale' is not a number"));
  EXPECT_EQ(warnings[0].find('\n'), std::string::npos);
}

// One triangle whose front faces away from the automatic view: its scene draws both sides
// and lights them as fronts, so that it is neither culled away nor lit from behind.
TEST(SceneFromModelOpenMesh, TriangleSeenFromBehindIsDrawnAndLit) {
  Scene scene = SceneFromModel(Other("back_triangle.obj"));
  EXPECT_EQ(scene.cull, CullMode::kNone);
  EXPECT_TRUE(scene.two_sided);
  scene.width = 64;
  scene.height = 48;
  RenderStats stats;
  const Image image = Render(scene, {}, &stats);
  EXPECT_GT(stats.pixels_shaded, 0u);
  // Lit by the default light, not only by the ambient term (0.1 x the material's 0.8).
  int brightest = 0;
  for (const uint8_t v : image.rgb) brightest = std::max(brightest, int(v));
  EXPECT_GT(brightest, 100);
}

// A closed mesh shows as much front as back from any direction: culled as usual.
TEST(SceneFromModelOpenMesh, ClosedMeshKeepsBackFaceCulling) {
  for (const std::string name : {"cube.off", "cube.dae"}) {
    const Scene scene = SceneFromModel(Other(name));
    EXPECT_EQ(scene.cull, CullMode::kBack) << name;
    EXPECT_FALSE(scene.two_sided) << name;
  }
}

}  // namespace
}  // namespace fastshade
