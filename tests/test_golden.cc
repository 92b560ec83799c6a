// Golden images: small models in every format and the built-in scene in every shading
// model, compared with checked-in PNGs (tests/data/golden). A failure writes the render
// and a difference image (|a-b| x 32) to the test output folder. Regenerate after an
// intended change with FASTSHADE_UPDATE_GOLDEN=1, and look at every image before
// committing it.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "fastshade/fastshade.h"

namespace fastshade {
namespace {

namespace fs = std::filesystem;

struct GoldenCase {
  std::string name;   // golden file stem
  std::string input;  // model under tests/data, or "builtin"
  ShadingModel model;
};

void PrintTo(const GoldenCase& c, std::ostream* os) { *os << c.name; }

std::string PrintName(const ::testing::TestParamInfo<GoldenCase>& info) { return info.param.name; }

class Golden : public ::testing::TestWithParam<GoldenCase> {};

TEST_P(Golden, MatchesCheckedInImage) {
  const GoldenCase& c = GetParam();
  Scene scene = c.input == "builtin" ? BuiltinScene()
                                     : SceneFromModel(std::string(FASTSHADE_TEST_DATA) + "/" + c.input);
  scene.width = 192;
  scene.height = 144;
  if (c.input == "builtin") scene.height = 108;
  scene.shading.model = c.model;
  scene.shading.method.clear();
  const Image image = Render(scene);

  const fs::path golden = fs::path(FASTSHADE_TEST_DATA) / "golden" / (c.name + ".png");
  if (std::getenv("FASTSHADE_UPDATE_GOLDEN")) {
    fs::create_directories(golden.parent_path());
    WriteImage(image, golden.string());
    GTEST_SKIP() << "wrote " << golden;
  }
  ASSERT_TRUE(fs::exists(golden)) << golden << " is missing (FASTSHADE_UPDATE_GOLDEN=1 writes it)";
  const Image expected = ReadImage(golden.string());
  ASSERT_EQ(expected.width, image.width);
  ASSERT_EQ(expected.height, image.height);
  // Phong may differ by one 8-bit level between SIMD targets (exp/log against pow); no
  // pixel may differ by more.
  int maxDiff = 0;
  Image diff(image.width, image.height);
  for (size_t i = 0; i < image.rgb.size(); ++i) {
    const int d = std::abs(int(image.rgb[i]) - int(expected.rgb[i]));
    maxDiff = std::max(maxDiff, d);
    diff.rgb[i] = uint8_t(std::min(255, d * 32));
  }
  if (maxDiff > 1) {
    const fs::path out = fs::path(FASTSHADE_TEST_OUT) / "golden";
    fs::create_directories(out);
    WriteImage(image, (out / (c.name + ".actual.png")).string());
    WriteImage(diff, (out / (c.name + ".diff.png")).string());
  }
  EXPECT_LE(maxDiff, 1) << "render differs from " << golden << "; see " << FASTSHADE_TEST_OUT << "/golden";
}

INSTANTIATE_TEST_SUITE_P(
    Formats, Golden,
    ::testing::Values(GoldenCase{"cube_obj", "models/cube.obj", ShadingModel::kPhong},
                      GoldenCase{"tetra_nonormals_obj", "models/tetra_nonormals.obj", ShadingModel::kGouraud},
                      GoldenCase{"multi_group_obj", "models/multi_group.obj", ShadingModel::kPhong},
                      GoldenCase{"cube_ascii_ply", "models/cube_ascii.ply", ShadingModel::kFlat},
                      GoldenCase{"cube_binary_ply", "models/cube_binary.ply", ShadingModel::kGouraud},
                      GoldenCase{"cube_ascii_stl", "models/cube_ascii.stl", ShadingModel::kPhong},
                      GoldenCase{"cube_binary_stl", "models/cube_binary.stl", ShadingModel::kFlat},
                      GoldenCase{"scene_gltf", "models/scene.gltf", ShadingModel::kPhong},
                      GoldenCase{"scene_glb", "models/scene.glb", ShadingModel::kGouraud},
                      GoldenCase{"teapot_flat", "builtin", ShadingModel::kFlat},
                      GoldenCase{"teapot_gouraud", "builtin", ShadingModel::kGouraud},
                      GoldenCase{"teapot_phong", "builtin", ShadingModel::kPhong}),
    PrintName);

}  // namespace
}  // namespace fastshade
