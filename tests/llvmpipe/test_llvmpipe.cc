// Compares fastshade's images with Mesa llvmpipe's (fastshade_osmesa) for the same scenes:
// an independent implementation of the same lighting model and projection, so PSNR >= 40 dB
// says fastshade rasterizes and shades correctly, not just consistently with itself.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "fastshade/error.h"
#include "fastshade/image.h"
#include "fastshade/io.h"
#include "fastshade/render.h"
#include "fastshade/scene.h"

namespace fs = std::filesystem;

namespace {

constexpr double kMinPsnr = 40.0;
constexpr int kWidth = 640;
constexpr int kHeight = 360;

std::string Quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// A fresh directory per process: the tests of this binary may run in parallel under ctest.
const fs::path& TempDir() {
  static const fs::path dir = [] {
    std::string pattern = (fs::temp_directory_path() / "fastshade_llvmpipe_XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) throw fastshade::Error("mkdtemp failed");
    return fs::path(pattern);
  }();
  return dir;
}

// Removes TempDir() after the last test; the images worth keeping go to FASTSHADE_TEST_OUT.
class TempDirCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(TempDir(), ec);
  }
};
[[maybe_unused]] ::testing::Environment* const kCleanup =
    ::testing::AddGlobalTestEnvironment(new TempDirCleanup);

// A unit UV sphere, counter-clockwise from outside, with exact normals; the poles are fans so
// it has no degenerate triangles. `open` keeps only the upper half, so that its inside shows
// (two-sided lighting, no culling). Written as OBJ so both renderers load it through the same
// loader as a user's file.
fs::path WriteSphereObj(const std::string& name, int slices, int stacks, bool open) {
  const fs::path path = TempDir() / name;
  if (fs::exists(path)) return path;
  std::ofstream out(path);
  out << "# UV sphere, " << slices << " slices, " << stacks << " stacks\n";
  const float pi = std::numbers::pi_v<float>;
  const int rings = open ? stacks / 2 : stacks - 1;  // rings between the poles
  out << "v 0 1 0\nvn 0 1 0\n";                      // vertex 1: north pole
  for (int j = 1; j <= rings; ++j) {
    const float theta = pi * float(j) / float(stacks);
    for (int i = 0; i < slices; ++i) {
      const float phi = 2 * pi * float(i) / float(slices);
      const float x = std::sin(theta) * std::cos(phi), y = std::cos(theta),
                  z = -std::sin(theta) * std::sin(phi);
      out << "v " << x << " " << y << " " << z << "\nvn " << x << " " << y << " " << z << "\n";
    }
  }
  auto ring = [slices](int j, int i) { return 2 + (j - 1) * slices + (i % slices); };  // j >= 1
  auto face = [&out](int a, int b, int c) {
    out << "f " << a << "//" << a << " " << b << "//" << b << " " << c << "//" << c << "\n";
  };
  // phi grows counter-clockwise seen from +y, so (pole, i, i+1) is counter-clockwise from outside.
  for (int i = 0; i < slices; ++i) face(1, ring(1, i), ring(1, i + 1));
  for (int j = 1; j < rings; ++j) {
    for (int i = 0; i < slices; ++i) {
      face(ring(j, i), ring(j + 1, i), ring(j + 1, i + 1));
      face(ring(j, i), ring(j + 1, i + 1), ring(j, i + 1));
    }
  }
  if (!open) {
    out << "v 0 -1 0\nvn 0 -1 0\n";
    const int south = 2 + rings * slices;
    for (int i = 0; i < slices; ++i) face(ring(rings, i), south, ring(rings, i + 1));
  }
  return path;
}

// A scene file with what the single-model scenes leave at their defaults: an explicit close,
// wide camera (strong perspective), perspective-correct interpolation, no culling with
// two-sided lighting (the open hemisphere shows its inside), rotated, scaled and translated
// models drawn in order, three coloured lights, and a coarse sphere near the camera whose big
// triangles make perspective-correct interpolation visibly different from screen-linear.
fs::path WriteJsonScene() {
  const fs::path path = TempDir() / "scene.json";
  if (fs::exists(path)) return path;
  WriteSphereObj("hemisphere.obj", 64, 32, /*open=*/true);
  WriteSphereObj("sphere.obj", 96, 48, /*open=*/false);
  WriteSphereObj("coarse_sphere.obj", 8, 4, /*open=*/false);
  std::ofstream out(path);
  out << R"({
  "version": 1,
  "image": {"width": 640, "height": 360, "background": [0.1, 0.12, 0.15]},
  "camera": {"eye": [0.4, 1.2, 2.6], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y": 70,
             "near": 0.1, "far": 20},
  "ambient": [0.15, 0.12, 0.1],
  "lights": [
    {"direction": [-0.4, 0.8, 0.6], "color": [1.0, 0.95, 0.9]},
    {"direction": [0.7, 0.2, -0.6], "color": [0.2, 0.3, 0.5]},
    {"direction": [0.1, -1.0, 0.3], "color": [0.3, 0.2, 0.1]}
  ],
  "models": [
    {"file": "hemisphere.obj",
     "transform": {"scale": 1.2, "rotate_deg": [-50, 10, 75], "translate": [-0.3, 0, 0]},
     "material": {"ambient": [0.3, 0.6, 0.9], "diffuse": [0.3, 0.6, 0.9],
                  "specular": [0.7, 0.7, 0.7], "shininess": 40}},
    {"file": "sphere.obj",
     "transform": {"scale": 0.45, "rotate_deg": [0, 0, 0], "translate": [0.9, -0.2, 0.5]},
     "material": {"ambient": [0.9, 0.7, 0.2], "diffuse": [0.9, 0.7, 0.2],
                  "specular": [0.4, 0.4, 0.4], "shininess": 12}},
    {"file": "coarse_sphere.obj",
     "transform": {"scale": 0.5, "rotate_deg": [10, 20, 0], "translate": [-0.6, -0.75, 1.1]},
     "material": {"ambient": [0.8, 0.3, 0.5], "diffuse": [0.8, 0.3, 0.5],
                  "specular": [0.6, 0.6, 0.6], "shininess": 30}}
  ],
  "shading": {"model": "phong", "perspective_correct": true},
  "cull": "none",
  "two_sided": true
}
)";
  return path;
}

// The first model file in tests/data/models/, if any (sorted, so the choice is stable).
std::optional<fs::path> DataModel() {
  const fs::path dir = fs::path(FASTSHADE_TEST_DATA) / "models";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return std::nullopt;
  std::vector<fs::path> found;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    std::string ext = entry.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    if (entry.is_regular_file() &&
        (ext == ".obj" || ext == ".ply" || ext == ".stl" || ext == ".gltf" || ext == ".glb")) {
      found.push_back(entry.path());
    }
  }
  if (found.empty()) return std::nullopt;
  std::sort(found.begin(), found.end());
  return found.front();
}

struct Comparison {
  double psnr = 0;  // infinity for identical images
  int maxDiff = 0;
  size_t differingPixels = 0;
};

Comparison Compare(const fastshade::Image& a, const fastshade::Image& b) {
  Comparison result;
  double sumSq = 0;
  for (size_t p = 0; p < a.rgb.size(); p += 3) {
    bool differs = false;
    for (size_t c = 0; c < 3; ++c) {
      const int d = std::abs(int(a.rgb[p + c]) - int(b.rgb[p + c]));
      sumSq += double(d) * d;
      result.maxDiff = std::max(result.maxDiff, d);
      differs |= d != 0;
    }
    result.differingPixels += differs;
  }
  const double mse = sumSq / double(a.rgb.size());
  result.psnr = mse == 0 ? INFINITY : 10.0 * std::log10(255.0 * 255.0 / mse);
  return result;
}

fastshade::Image DiffImage(const fastshade::Image& a, const fastshade::Image& b) {
  fastshade::Image diff(a.width, a.height);
  for (size_t i = 0; i < a.rgb.size(); ++i) {
    diff.rgb[i] = uint8_t(std::min(255, 8 * std::abs(int(a.rgb[i]) - int(b.rgb[i]))));
  }
  return diff;
}

// Runs fastshade_osmesa; returns its image or fails the test with its stderr.
std::optional<fastshade::Image> RenderLlvmpipe(const std::string& inputArgs,
                                               fastshade::ShadingModel shading,
                                               const std::string& name) {
  const fs::path out = TempDir() / (name + "_llvmpipe.png");
  const fs::path err = TempDir() / (name + "_llvmpipe.err");
  const std::string command = Quote(FASTSHADE_OSMESA) + " --shading " +
                              fastshade::ToString(shading) + " --size " + std::to_string(kWidth) +
                              "x" + std::to_string(kHeight) + " " + inputArgs + " -o " +
                              Quote(out.string()) + " 2>" + Quote(err.string());
  const int status = std::system(command.c_str());
  if (status != 0) {
    std::ifstream in(err);
    const std::string message((std::istreambuf_iterator<char>(in)),
                              std::istreambuf_iterator<char>());
    ADD_FAILURE() << command << " failed (status " << status << "): " << message;
    return std::nullopt;
  }
  return fastshade::ReadImage(out.string());
}

enum class SceneCase { kTeapot, kSphere, kDataModel, kJsonScene };

const char* CaseName(SceneCase c) {
  switch (c) {
    case SceneCase::kTeapot:
      return "teapot";
    case SceneCase::kSphere:
      return "sphere";
    case SceneCase::kDataModel:
      return "model";
    case SceneCase::kJsonScene:
      return "json";
  }
  return "?";
}

using Param = std::tuple<SceneCase, fastshade::ShadingModel>;

class LlvmpipeTest : public ::testing::TestWithParam<Param> {};

TEST_P(LlvmpipeTest, MatchesFastshade) {
  const auto [sceneCase, shading] = GetParam();
  const std::string name = std::string(CaseName(sceneCase)) + "_" + fastshade::ToString(shading);

  // The same Scene both ways: fastshade_osmesa builds it from the same arguments with the same
  // library calls and applies the same overrides (shading model, size).
  fastshade::Scene scene;
  std::string inputArgs;
  switch (sceneCase) {
    case SceneCase::kTeapot:
      scene = fastshade::BuiltinScene();
      inputArgs = "--builtin";
      break;
    case SceneCase::kSphere: {
      const fs::path obj = WriteSphereObj("sphere.obj", 96, 48, /*open=*/false);
      scene = fastshade::SceneFromModel(obj.string());
      inputArgs = Quote(obj.string());
      break;
    }
    case SceneCase::kDataModel: {
      const std::optional<fs::path> model = DataModel();
      if (!model) GTEST_SKIP() << "no model in " << FASTSHADE_TEST_DATA << "/models";
      scene = fastshade::SceneFromModel(model->string());
      inputArgs = Quote(model->string());
      break;
    }
    case SceneCase::kJsonScene: {
      const fs::path json = WriteJsonScene();
      scene = fastshade::LoadScene(json.string());
      inputArgs = Quote(json.string());
      break;
    }
  }
  scene.shading.model = shading;
  scene.shading.method.clear();
  scene.width = kWidth;
  scene.height = kHeight;

  const fastshade::Image ours = fastshade::Render(scene);
  const std::optional<fastshade::Image> theirs = RenderLlvmpipe(inputArgs, shading, name);
  if (!theirs) return;
  ASSERT_EQ(theirs->width, ours.width);
  ASSERT_EQ(theirs->height, ours.height);

  const Comparison c = Compare(ours, *theirs);
  std::printf("[ llvmpipe ] %-16s PSNR %6.2f dB, max diff %3d, %zu of %d pixels differ\n",
              name.c_str(), c.psnr, c.maxDiff, c.differingPixels, kWidth * kHeight);
  RecordProperty("psnr_db", std::to_string(c.psnr));
  RecordProperty("max_diff", c.maxDiff);
  if (c.psnr < kMinPsnr) {
    const fs::path dir = FASTSHADE_TEST_OUT;
    fs::create_directories(dir);
    fastshade::WriteImage(ours, (dir / (name + "_fastshade.png")).string());
    fastshade::WriteImage(*theirs, (dir / (name + "_llvmpipe.png")).string());
    fastshade::WriteImage(DiffImage(ours, *theirs), (dir / (name + "_diff8.png")).string());
  }
  EXPECT_GE(c.psnr, kMinPsnr) << name << ": max diff " << c.maxDiff << "; images in "
                              << FASTSHADE_TEST_OUT << "/" << name
                              << "_{fastshade,llvmpipe,diff8}.png";
}

INSTANTIATE_TEST_SUITE_P(
    Scenes, LlvmpipeTest,
    ::testing::Combine(::testing::Values(SceneCase::kTeapot, SceneCase::kSphere,
                                         SceneCase::kDataModel, SceneCase::kJsonScene),
                       ::testing::Values(fastshade::ShadingModel::kFlat,
                                         fastshade::ShadingModel::kGouraud,
                                         fastshade::ShadingModel::kPhong)),
    [](const ::testing::TestParamInfo<Param>& param) {
      return std::string(CaseName(std::get<0>(param.param))) + "_" +
             fastshade::ToString(std::get<1>(param.param));
    });

// The reference must really be llvmpipe (fastshade_osmesa refuses anything else) and must
// report its timing line in the format the benchmarks parse.
TEST(Llvmpipe, TimingLine) {
  const fs::path out = TempDir() / "timing.json";
  const std::string command = Quote(FASTSHADE_OSMESA) +
                              " --builtin --size 320x180 --frames 3 --threads 2 > " +
                              Quote(out.string());
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  std::ifstream in(out);
  std::string line;
  std::getline(in, line);
  EXPECT_NE(line.find("\"renderer\":\"llvmpipe\""), std::string::npos) << line;
  EXPECT_NE(line.find("\"frames\":3"), std::string::npos) << line;
  EXPECT_NE(line.find("\"threads\":2"), std::string::npos) << line;
  EXPECT_NE(line.find("\"width\":320"), std::string::npos) << line;
  EXPECT_NE(line.find("\"median_ms\":"), std::string::npos) << line;
}

TEST(Llvmpipe, BadArgumentsFailWithOneLine) {
  const fs::path err = TempDir() / "bad.err";
  const std::string command =
      Quote(FASTSHADE_OSMESA) + " --shading nope --builtin -o x.png 2>" + Quote(err.string());
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  std::ifstream in(err);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_NE(lines[0].find("nope"), std::string::npos) << lines[0];
}

}  // namespace
