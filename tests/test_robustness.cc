// Hard cases (docs/ROBUSTNESS.md): triangles crossing the near plane, behind the camera,
// beyond the guard band, sub-pixel and zero-area; zero and NaN normals; shininess 0 and
// 10000; degenerate lights; resource limits (huge header claims refused without
// allocating for them, the triangle budget); and output safety of WriteImage.
//
// Every render here runs through both the SIMD kernels and the scalar reference and is
// compared: a NaN reaching a pixel makes them disagree (SIMD Max/Min map NaN to a bound,
// the scalar conversion does not), and in the asan preset UBSan's float-cast-overflow
// check reports it outright.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cfloat>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "fastshade/fastshade.h"
#include "test_scenes.h"

namespace fastshade {
namespace {

using ::testing::HasSubstr;
using scenes::MakeModel;

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

std::string Bad(const std::string& name) { return std::string(FASTSHADE_TEST_DATA) + "/bad/" + name; }

int MaxDiff(const Image& a, const Image& b) {
  int worst = 0;
  for (size_t i = 0; i < a.rgb.size(); ++i) worst = std::max(worst, std::abs(a.rgb[i] - b.rgb[i]));
  return worst;
}

// Renders with the SIMD kernels (2 threads) and the scalar reference and checks they
// agree as docs/ARCHITECTURE.md promises; returns the SIMD image and its stats.
Image RenderChecked(const Scene& scene, RenderStats* stats = nullptr) {
  RenderStats simdStats;
  const Image simd = Render(scene, {.threads = 2}, &simdStats);
  const Image scalar = Render(scene, {.threads = 1, .scalar_reference = true});
  EXPECT_EQ(simd.width, scene.width);
  EXPECT_EQ(simd.height, scene.height);
  EXPECT_EQ(simd.rgb.size(), size_t(scene.width) * scene.height * 3);
  EXPECT_LE(MaxDiff(simd, scalar), scene.shading.model == ShadingModel::kPhong ? 1 : 0);
  if (stats) *stats = simdStats;
  return simd;
}

int CountNot(const Image& img, uint8_t r, uint8_t g, uint8_t b) {
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const uint8_t* p = img.Pixel(x, y);
      n += p[0] != r || p[1] != g || p[2] != b;
    }
  return n;
}

Mesh Triangle(Vec3 a, Vec3 b, Vec3 c, Vec3 normal = {0, 0, 1}) {
  Mesh m;
  m.positions = {a, b, c};
  m.normals.assign(3, normal);
  m.indices = {0, 1, 2};
  return m;
}

// The camera at z = 3 looking down -z; background black; one light toward the camera.
Scene BaseScene(ShadingModel model, Mesh mesh) {
  Scene s;
  s.width = 67;  // not a multiple of the tile size
  s.height = 45;
  s.camera = Camera{{0, 0, 3}, {0, 0, 0}, {0, 1, 0}, 60, 0.1f, 100};
  s.background = {0, 0, 0};
  s.ambient = {0.2f, 0.2f, 0.2f};
  s.lights = {{{0.2f, 0.3f, 1}, {1, 1, 1}}};
  s.shading.model = model;
  s.cull = CullMode::kNone;
  s.models = {MakeModel(std::move(mesh), "mesh")};
  return s;
}

const ShadingModel kModels[] = {ShadingModel::kFlat, ShadingModel::kGouraud, ShadingModel::kPhong};

// Every shading model, plain, perspective-correct and two-sided.
template <typename F>
void ForEveryMode(const Mesh& mesh, F&& check) {
  for (ShadingModel model : kModels)
    for (int variant = 0; variant < 3; ++variant) {
      Scene s = BaseScene(model, mesh);
      s.shading.perspective_correct = variant == 1;
      s.two_sided = variant == 2;
      SCOPED_TRACE(std::string(ToString(model)) + " variant " + std::to_string(variant));
      check(s);
    }
}

// --- geometry ------------------------------------------------------------------------

TEST(Robustness, TriangleCrossingTheNearPlaneIsClippedAndDrawn) {
  // One corner behind the camera (z = 10 > eye z = 3), two in front.
  const Mesh mesh = Triangle({-1, -1, 0}, {1, -1, 0}, {0, 0.2f, 10});
  ForEveryMode(mesh, [](const Scene& s) {
    RenderStats stats;
    const Image img = RenderChecked(s, &stats);
    EXPECT_GT(CountNot(img, 0, 0, 0), 50);
    EXPECT_GE(stats.triangles_setup, 1u);
  });
}

TEST(Robustness, CornerExactlyAtTheEyeAndOnTheNearPlane) {
  // w = 0 at the eye; the near plane z_view = -0.1 exactly.
  for (const Mesh& mesh : {Triangle({0, 0, 3}, {1, -1, 0}, {-1, -1, 0}),
                           Triangle({-1, -1, 2.9f}, {1, -1, 2.9f}, {0, 1, 0})}) {
    ForEveryMode(mesh, [](const Scene& s) { RenderChecked(s); });
  }
}

TEST(Robustness, TriangleBehindTheCameraIsSkipped) {
  const Mesh mesh = Triangle({-1, -1, 5}, {1, -1, 5}, {0, 1, 5});
  ForEveryMode(mesh, [](const Scene& s) {
    RenderStats stats;
    const Image img = RenderChecked(s, &stats);
    EXPECT_EQ(CountNot(img, 0, 0, 0), 0);
    EXPECT_EQ(stats.triangles_setup, 0u);
  });
}

TEST(Robustness, EnormousTriangleBeyondTheGuardBandFillsTheView) {
  // Far beyond the guard band (2^16 pixels) on every side, in the plane z = 0.
  const float big = 1e7f;
  const Mesh mesh = Triangle({-big, -big, 0}, {big, -big, 0}, {0, big, 0});
  ForEveryMode(mesh, [](const Scene& s) {
    const Image img = RenderChecked(s);
    EXPECT_EQ(CountNot(img, 0, 0, 0), s.width * s.height) << "every pixel is covered";
  });
}

TEST(Robustness, HugeAndTinyCoordinatesWithTheAutomaticCamera) {
  // The automatic camera frames whatever is there; extreme scales must not produce NaN
  // pixels or crash (a model too large for float math may render empty).
  for (float scale : {1e-30f, 1e-20f, 1e-6f, 1e6f, 1e18f, 1e30f, 1e38f}) {
    SCOPED_TRACE(scale);
    Mesh mesh = Triangle(Vec3{-1, -1, 0} * scale, Vec3{1, -1, 0} * scale, Vec3{0, 1, 0} * scale);
    for (ShadingModel model : kModels) {
      Scene s = BaseScene(model, mesh);
      s.camera.reset();
      RenderChecked(s);
    }
  }
}

TEST(Robustness, SubPixelTrianglesAreDrawnOrSkippedConsistently) {
  // Triangles far smaller than a pixel, some around a pixel centre, some between centres.
  Mesh mesh;
  for (int i = 0; i < 200; ++i) {
    const float x = -1 + 0.01f * i, y = -0.5f + 0.005f * i, e = 1e-4f * float(1 + i % 7);
    const auto base = uint32_t(mesh.positions.size());
    mesh.positions.insert(mesh.positions.end(), {{x, y, 0}, {x + e, y, 0}, {x, y + e, 0}});
    mesh.normals.insert(mesh.normals.end(), 3, Vec3{0, 0, 1});
    mesh.indices.insert(mesh.indices.end(), {base, base + 1, base + 2});
  }
  ForEveryMode(mesh, [](const Scene& s) {
    const Image img = RenderChecked(s);
    EXPECT_LT(CountNot(img, 0, 0, 0), 200);
  });
}

TEST(Robustness, ZeroAreaTrianglesAreSkipped) {
  Mesh mesh;
  mesh.positions = {{-1, -1, 0}, {0, 0, 0}, {1, 1, 0}, {0.5f, -0.5f, 0}};
  mesh.normals.assign(4, {0, 0, 1});
  mesh.indices = {0, 1, 2,   // collinear
                  3, 3, 3,   // one point
                  0, 3, 0};  // two equal corners
  ForEveryMode(mesh, [](const Scene& s) {
    RenderStats stats;
    const Image img = RenderChecked(s, &stats);
    EXPECT_EQ(CountNot(img, 0, 0, 0), 0);
    EXPECT_EQ(stats.pixels_shaded, 0u);
  });
}

TEST(Robustness, NonFinitePositionsAreRefusedWithAClearError) {
  for (float bad : {kNaN, kInf, -kInf}) {
    Scene s = BaseScene(ShadingModel::kPhong, Triangle({bad, 0, 0}, {1, 0, 0}, {0, 1, 0}));
    try {
      Render(s);
      ADD_FAILURE() << "accepted a non-finite position";
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr("non-finite position"));
    }
  }
}

TEST(Robustness, TransformsThatOverflowSkipTheTriangles) {
  // Finite positions, but a scale that takes them to infinity in clip space.
  for (ShadingModel model : kModels) {
    Scene s = BaseScene(model, Triangle({-1, -1, 0}, {1, -1, 0}, {0, 1, 0}));
    s.models[0].transform.scale = {1e38f, 1e38f, 1e38f};
    s.models[0].transform.translate = {3e38f, 0, 0};
    RenderChecked(s);
  }
}

// --- normals and lighting ------------------------------------------------------------

TEST(Robustness, ZeroLengthNormalsGiveAmbientOnly) {
  const Mesh mesh = Triangle({-1, -1, 0}, {1, -1, 0}, {0, 1, 0}, {0, 0, 0});
  for (ShadingModel model : {ShadingModel::kGouraud, ShadingModel::kPhong}) {
    Scene s = BaseScene(model, mesh);
    s.models[0].material.ambient = {1, 1, 1};
    const Image img = RenderChecked(s);
    const uint8_t* p = img.Pixel(s.width / 2, s.height / 2);
    EXPECT_EQ(p[0], 51) << "ambient 0.2 only";  // round(0.2 * 255)
  }
}

TEST(Robustness, OppositeNormalsCancellingInsideATriangleStayFinite) {
  // Phong interpolates n = 0 somewhere inside; that pixel is ambient only.
  Mesh mesh = Triangle({-1, -1, 0}, {1, -1, 0}, {0, 1, 0});
  mesh.normals = {{0, 0, 1}, {0, 0, -1}, {1e-30f, 0, 0}};
  ForEveryMode(mesh, [](const Scene& s) { RenderChecked(s); });
}

TEST(Robustness, NaNNormalsAreRefusedByRenderAndReplacedByTheLoader) {
  Scene s = BaseScene(ShadingModel::kPhong, Triangle({-1, -1, 0}, {1, -1, 0}, {0, 1, 0}, {kNaN, 0, 1}));
  EXPECT_THROW(Render(s), Error);
  // From a file: normals that are NaN or zero are not used; smooth normals are computed.
  const std::string path = std::string(FASTSHADE_TEST_OUT) + "/nan_normals.obj";
  std::ofstream(path) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn nan nan nan\nvn 0 0 0\nvn 0 0 1\n"
                         "f 1//1 2//2 3//3\n";
  const Mesh loaded = LoadModel(path);
  ASSERT_EQ(loaded.normals.size(), 3u);
  for (const Vec3& n : loaded.normals) EXPECT_NEAR(n.z, 1.0f, 1e-6f);
}

TEST(Robustness, ShininessZeroAndTenThousand) {
  const Mesh sphere = scenes::UvSphere(16, 32, 1.0f);
  for (float shininess : {0.0f, 1e-6f, 1.0f, 10000.0f}) {
    for (ShadingModel model : kModels) {
      Scene s = BaseScene(model, sphere);
      s.models[0].material.shininess = shininess;
      SCOPED_TRACE(std::to_string(shininess) + " " + ToString(model));
      const Image img = RenderChecked(s);
      EXPECT_GT(CountNot(img, 0, 0, 0), 500);
    }
  }
}

TEST(Robustness, ZeroLightDirectionIsAnErrorNamingTheLight) {
  Scene s = BaseScene(ShadingModel::kPhong, Triangle({-1, -1, 0}, {1, -1, 0}, {0, 1, 0}));
  s.lights.push_back({{0, 0, 0}, {1, 1, 1}});
  try {
    Render(s);
    FAIL() << "accepted a zero light direction";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("light 1"));
    EXPECT_THAT(e.what(), HasSubstr("zero direction"));
  }
}

TEST(Robustness, TinyAndHugeLightDirectionsAreNormalized) {
  // Their squared length under- or overflows a float; they still mean a direction.
  const Mesh mesh = Triangle({-1, -1, 0}, {1, -1, 0}, {0, 1, 0});
  for (ShadingModel model : kModels) {
    Scene ref = BaseScene(model, mesh);
    ref.lights = {{{0, 0, 1}, {1, 1, 1}}};
    const Image expected = RenderChecked(ref);
    for (float scale : {1e-40f, 1e-30f, 1e30f, FLT_MAX}) {
      Scene s = ref;
      s.lights[0].direction = {0, 0, scale};
      SCOPED_TRACE(scale);
      EXPECT_EQ(MaxDiff(RenderChecked(s), expected), 0);
    }
  }
}

TEST(Robustness, DegenerateCamerasRenderOrFailClearly) {
  const Mesh mesh = Triangle({-1, -1, 0}, {1, -1, 0}, {0, 1, 0});
  for (ShadingModel model : kModels) {
    Scene s = BaseScene(model, mesh);
    s.camera->up = {0, 0, 1};  // parallel to the view direction
    EXPECT_GT(CountNot(RenderChecked(s), 0, 0, 0), 100);
    s.camera->up = {0, 0, 0};
    EXPECT_GT(CountNot(RenderChecked(s), 0, 0, 0), 100);
    s.camera->up = {0, 1, 0};
    s.camera->near = 1e-30f;
    s.camera->far = 1e30f;
    RenderChecked(s);
    s.camera->near = 0.1f;
    s.camera->far = 100;
    s.camera->fov_y = 1e-4f;
    RenderChecked(s);
    s.camera->fov_y = 179.99f;
    RenderChecked(s);
    s.camera->eye = {0, 0, 1e30f};
    RenderChecked(s);
    s.camera->eye = s.camera->target;
    EXPECT_THROW(Render(s), Error);
  }
}

// --- inputs found by fuzzing (tests/fuzz, docs/ROBUSTNESS.md) ---------------------------

struct Regression {
  const char* file;
  const char* message;
};

TEST(FuzzRegressions, RefusedWithAClearError) {
  for (const Regression& r : {
           // fuzz_ply: a PLY face list of length 0 made assimp's post-processing abort().
           Regression{"zero_index_face.ply", "face 1 has no vertex indices"},
           // fuzz_gltf (CI smoke run, seed 1): a primitive without POSITION made assimp's
           // glTF 2 importer dereference a null accessor.
           Regression{"no_position.gltf", "mesh 0 primitive 0 has no POSITION attribute"},
       }) {
    SCOPED_TRACE(r.file);
    try {
      LoadModel(Bad(r.file));
      ADD_FAILURE() << "loaded";
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr(r.message));
    }
  }
}

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The message of the Error that loading `path` throws; fails the test if it loads.
std::string LoadError(const std::string& path, const LoadOptions& options = {}) {
  try {
    LoadModel(path, options);
    ADD_FAILURE() << path << " loaded";
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(FuzzRegressions, HostilePolygonIsRefusedAtOnce) {
  // Issue 23: a 2 KB fuzzed PLY whose last face claims 98,120 corners took 19.5 s in
  // assimp's triangulation. Its vertex lines are mangled as well: assimp reads one
  // element per line, so the precheck refuses the first short line.
  auto start = std::chrono::steady_clock::now();
  std::string what = LoadError(Bad("polygon_98k.ply"));
  EXPECT_LT(SecondsSince(start), 0.5);
  EXPECT_THAT(what, HasSubstr("polygon_98k.ply: malformed PLY: line 36: 'vertex' element 20 ends after 4 values"));
  EXPECT_EQ(what.find('\n'), std::string::npos);

  // The same claim in whole lines: the per-face limit refuses it before anything is read.
  start = std::chrono::steady_clock::now();
  what = LoadError(Bad("polygon_98k_lines.ply"));
  EXPECT_LT(SecondsSince(start), 0.5);
  EXPECT_THAT(what, HasSubstr("polygon_98k_lines.ply: PLY line 20: 'face' element 2 has 98120 corners, more than "
                              "the limit of 1024 per face (--max-face-vertices)"));

  // With the limit raised, the claim is checked against its line, which holds 3 of the
  // 98,120 values.
  LoadOptions options;
  options.max_face_vertices = 1'000'000;
  EXPECT_THAT(LoadError(Bad("polygon_98k_lines.ply"), options),
              HasSubstr("line 20: 'face' element 2 ends after 4 values, too few for its properties"));
}

TEST(FuzzRegressions, PlyElementsAreReadOneLineEach) {
  // assimp takes each element from one line, so an element split over two lines would be
  // misread (zeros for the missing values): refused, naming the line.
  EXPECT_THAT(LoadError(Bad("split_element.ply")),
              HasSubstr("split_element.ply: malformed PLY: line 17: 'vertex' element 7 ends after 2 values"));
  // Blender 2.47 wrote its banner as a header line without "comment"; assimp skips such a
  // line, and the file is a good cube.
  const Mesh mesh = LoadModel(std::string(FASTSHADE_TEST_DATA) + "/models/blender247_header.ply");
  EXPECT_EQ(mesh.TriangleCount(), 12u);
  // A face within the limit loads: a pentagon, triangulated.
  const std::string path = std::string(FASTSHADE_TEST_OUT) + "/pentagon.ply";
  std::ofstream(path) << "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\n"
                         "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                         "0 0 0\n2 0 0\n3 1 0\n1 2 0\n-1 1 0\n5 0 1 2 3 4\n";
  EXPECT_EQ(LoadModel(path).TriangleCount(), 3u);
  LoadOptions options;
  options.max_face_vertices = 4;
  EXPECT_THAT(LoadError(path, options), HasSubstr("has 5 corners, more than the limit of 4 per face"));
  // The triangles a polygon makes (n - 2) meet the triangle budget before assimp
  // triangulates it.
  options = {};
  options.max_triangles = 2;
  EXPECT_THAT(LoadError(path, options), HasSubstr("model has 3 triangles, more than the limit of 2"));
}

TEST(FuzzRegressions, HugeObjPolygonIsRefusedAtOnce) {
  // One `f` line of 20,000 corners took 31 s in assimp's triangulation (issue 23): the
  // per-face limit refuses it in the precheck. Within the limit a polygon loads.
  const std::string path = std::string(FASTSHADE_TEST_OUT) + "/polygon_20k.obj";
  {
    std::ofstream f(path);
    constexpr int kCorners = 20000;
    for (int i = 0; i < kCorners; ++i) {
      const double a = 2 * 3.14159265358979 * i / kCorners;
      f << "v " << std::cos(a) << " " << std::sin(a) << " 0\n";
    }
    f << "f";
    for (int i = 1; i <= kCorners; ++i) f << " " << i;
    f << "\n";
  }
  const auto start = std::chrono::steady_clock::now();
  const std::string what = LoadError(path);
  EXPECT_LT(SecondsSince(start), 0.5);
  EXPECT_THAT(what, HasSubstr("polygon_20k.obj: line 20001: face has 20000 corners, more than the limit of 1024 per "
                              "face (--max-face-vertices)"));
  const std::string hexagon = std::string(FASTSHADE_TEST_OUT) + "/hexagon.obj";
  std::ofstream(hexagon) << "v 1 0 0\nv 0.5 0.87 0\nv -0.5 0.87 0\nv -1 0 0\nv -0.5 -0.87 0\nv 0.5 -0.87 0\n"
                            "f 1 2 3 4 5 6\n";
  EXPECT_EQ(LoadModel(hexagon).TriangleCount(), 4u);
  LoadOptions options;
  options.max_face_vertices = 5;
  EXPECT_THAT(LoadError(hexagon, options), HasSubstr("line 7: face has 6 corners, more than the limit of 5 per face"));
}

TEST(FuzzRegressions, ErrorsAreOneLineWhateverTheyQuote) {
  // Issue 23: a scene key holding a raw newline (JSON "shad\ng") was quoted into a
  // two-line error. Every Error escapes control characters where it is made.
  try {
    LoadScene(Bad("newline_key.json"));
    ADD_FAILURE() << "parsed";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(R"(newline_key.json: unknown key "shad\ng")"));
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
  }
  EXPECT_STREQ(Error("a\nb\r\tc\x01\x7f").what(), R"(a\nb\r\tc\x01\x7f)");
  EXPECT_STREQ(Error(std::string("plain: text")).what(), "plain: text");
  // A file name with a line break in it.
  const std::string what = LoadError(std::string(FASTSHADE_TEST_OUT) + "/no\nsuch.ply");
  EXPECT_THAT(what, HasSubstr(R"(no\nsuch.ply: )"));
}

TEST(FuzzRegressions, AssimpGltfOverflowFileIsReadByTheDirectReader) {
  // Issue 23: assimp 5.2.5's glTF 2 importer read past a heap buffer on this file (an
  // accessor whose byteOffset pushes it past its bufferView). glTF 2 no longer goes to
  // assimp; the direct reader checks every accessor it reads (run under ASan in CI).
  const Mesh mesh = LoadModel(Bad("assimp_gltf_overflow.gltf"));
  EXPECT_GT(mesh.TriangleCount(), 0u);
  EXPECT_NO_THROW(ValidateMesh(mesh, "assimp_gltf_overflow.gltf"));
}

TEST(FuzzRegressions, JsonNumberOverflowIsAnError) {
  // fuzz_scene (CI smoke run): a number like 36666e666666666 made nlohmann throw its own
  // out_of_range exception instead of a fastshade::Error.
  for (const char* text : {R"({"models": [{"file": "x.obj"}], "ambient": [1e999, 0, 0]})",
                           R"(36666e666666666)"}) {
    try {
      ParseScene(text, ".", "s.json");
      ADD_FAILURE() << text << " parsed";
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr("s.json"));
    }
  }
}

TEST(FuzzRegressions, OverflowingLightingIsBlackOnEveryPath) {
  // fuzz_render (CI smoke run): finite but huge light colours and materials make
  // inf + (-inf) = NaN in the lighting sum, and converting NaN to a byte is undefined
  // behaviour. Both paths must give black there, and the same bytes.
  Scene scene = scenes::SphereOnPlane(64, 48, ShadingModel::kPhong);
  scene.lights = {{{0.3f, 0.8f, 0.6f}, {3e38f, 3e38f, 3e38f}}, {{0.3f, 0.8f, 0.6f}, {-3e38f, -3e38f, -3e38f}}};
  for (Model& m : scene.models) m.material.diffuse = {1e38f, 1e38f, 1e38f};
  for (ShadingModel model : {ShadingModel::kFlat, ShadingModel::kGouraud, ShadingModel::kPhong}) {
    scene.shading.model = model;
    const Image simd = Render(scene, {.threads = 2});
    const Image scalar = Render(scene, {.threads = 1, .scalar_reference = true});
    EXPECT_EQ(simd.rgb, scalar.rgb) << ToString(model);
  }
}

TEST(FuzzRegressions, ClippingHugeCoordinatesNeverOverflowsSetup) {
  // fuzz_render: vertices near 1e20 seen from a camera 1e6 away. Clipping them against
  // the guard band cancels catastrophically in float, so a clipped vertex can land far
  // outside the band (or at inf/NaN), where the fixed-point edge setup would overflow
  // int64 (UB, reported by UBSan). Setup must drop such pieces.
  Mesh mesh;
  mesh.positions = {{-0x1.5af1d8p+66f, 0x1p-1f, -0x1.e848p+19f}, {0x1.98c7e2p-5f, 0x1p+0f, -0x1.99999ap-5f},
                    {0x1.e848p+19f, 0x0p+0f, 0x1.98c7e2p-5f},    {0x1.e848p+19f, -0x1.5af1d8p+66f, -0x1p+1f},
                    {0x0p+0f, -0x1p+0f, 0x1.0624dep-10f},        {0x1.16af9ap+29f, 0x1p+0f, 0x0p+0f}};
  mesh.normals = {{0, 0, -1}, {0, 0, -1}, {0, 0, -1}, {0, 0, 1}, {-0x1.3338a2p+12f, 0x1.d2ff8p+53f, -0x1.e848p+19f},
                  {0, 0, 1}};
  mesh.indices = {1, 2, 4, 5, 0, 1, 1, 2, 2, 5, 1, 5, 0, 3, 2, 3, 0, 0, 4, 5, 0, 3, 5, 2, 1, 5, 3, 0, 3, 5,
                  0, 3, 1, 0, 4, 4, 0, 5, 5, 3, 3, 0, 0, 3, 3, 5, 0, 0, 2, 3, 2, 4, 0, 1, 1, 2, 0, 5, 3, 0};
  for (ShadingModel model : kModels) {
    Scene s = BaseScene(model, mesh);
    s.width = 7;
    s.height = 5;
    s.camera = Camera{{0x1.e848p+19f, 0x1.79ca1p-67f, 0x1.7p+2f}, {0, 0, 0}, {0, 1, 0}, 40, 0.05f, 100};
    s.lights = {{{0x1.99999ap-5f, 0, -0x1.af9acap+25f}, {1, 1, 1}}};
    s.models[0].material.shininess = 1000;
    s.cull = CullMode::kBack;
    s.two_sided = true;
    RenderChecked(s);
  }
}

// --- resource limits -----------------------------------------------------------------

long PeakRssKb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

TEST(Limits, HugeHeaderClaimsAreRefusedWithoutAllocatingForThem) {
  // Each file claims 10^9 vertices or triangles (or a 12 GB buffer) and holds a few.
  // ctest runs every test in its own process, so the peak RSS before is this test's.
  const long before = PeakRssKb();
  const auto start = std::chrono::steady_clock::now();
  for (const char* name : {"huge_claim.ply", "huge_claim_binary.ply", "huge_claim.stl",
                           "huge_claim.gltf", "huge_claim_buffer.gltf", "huge_claim.glb"}) {
    SCOPED_TRACE(name);
    try {
      LoadModel(Bad(name));
      ADD_FAILURE() << "loaded";
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr(name));
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(seconds, 2.0);
  EXPECT_LT(PeakRssKb() - before, 64 * 1024) << "peak RSS grew by more than 64 MB";
}

TEST(Limits, TriangleBudgetIsAClearError) {
  LoadOptions options;
  options.max_triangles = 5;
  try {
    LoadModel(std::string(FASTSHADE_TEST_DATA) + "/models/cube.obj", options);
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("12 triangles, more than the limit of 5"));
  }
}

TEST(Limits, TriangleBudgetCoversTheWholeScene) {
  const std::string dir = std::string(FASTSHADE_TEST_DATA) + "/models";
  const std::string twoCubes = R"({"models": [{"file": "cube.obj"}, {"file": "cube.obj"}]})";
  LoadOptions options;
  options.max_triangles = 24;
  EXPECT_EQ(ParseScene(twoCubes, dir, "s.json", options).models.size(), 2u);
  options.max_triangles = 23;
  try {
    ParseScene(twoCubes, dir, "s.json", options);
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("cube.obj"));
    EXPECT_THAT(e.what(), HasSubstr("limit"));
  }
  // The scene can lower the budget, never raise it.
  const std::string lowered = R"({"max_triangles": 12, "models": [{"file": "cube.obj"}, {"file": "cube.obj"}]})";
  options.max_triangles = 1000;
  EXPECT_THROW(ParseScene(lowered, dir, "s.json", options), Error);
  const std::string raised = R"({"max_triangles": 1000, "models": [{"file": "cube.obj"}, {"file": "cube.obj"}]})";
  options.max_triangles = 23;
  EXPECT_THROW(ParseScene(raised, dir, "s.json", options), Error);
  for (const char* bad : {R"({"max_triangles": 0, "models": [{"file": "cube.obj"}]})",
                          R"({"max_triangles": -1, "models": [{"file": "cube.obj"}]})",
                          R"({"max_triangles": "many", "models": [{"file": "cube.obj"}]})"}) {
    try {
      ParseScene(bad, dir, "s.json");
      ADD_FAILURE() << bad;
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr("max_triangles"));
    }
  }
}

TEST(Limits, ImageSizeIsBounded) {
  Scene s = BaseScene(ShadingModel::kFlat, Triangle({-1, -1, 0}, {1, -1, 0}, {0, 1, 0}));
  const std::pair<int, int> sizes[] = {{0, 10}, {10, 0}, {-1, 10}, {kMaxImageSide + 1, 1}, {1, kMaxImageSide + 1}};
  for (auto [w, h] : sizes) {
    s.width = w;
    s.height = h;
    try {
      Render(s);
      ADD_FAILURE() << w << "x" << h;
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr("out of range"));
    }
  }
  s.width = kMaxImageSide;  // the largest side works (one row keeps this test small)
  s.height = 1;
  EXPECT_EQ(Render(s).rgb.size(), size_t(kMaxImageSide) * 3);
}

// --- output safety -------------------------------------------------------------------

std::string OutDir(const std::string& name) {
  const std::string dir = std::string(FASTSHADE_TEST_OUT) + "/robustness_" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::vector<std::string> Entries(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(OutputSafety, FailedWriteLeavesTheOldFileAndNoTemporary) {
  const std::string dir = OutDir("failed");
  const std::string path = dir + "/out.png";
  std::ofstream(path) << "old contents";
  Image bad(4, 4);
  bad.rgb.resize(5);  // inconsistent: refused before any file is created
  EXPECT_THROW(WriteImage(bad, path), Error);
  EXPECT_THROW(WriteImage(Image(4, 4), dir + "/out.bmp"), Error);
  EXPECT_THROW(WriteImage(Image(4, 4), dir + "/no/such/dir/out.png"), Error);
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "old contents");
  EXPECT_EQ(Entries(dir), std::vector<std::string>{"out.png"});
}

TEST(OutputSafety, ReadOnlyDirectoryFailsCleanly) {
  if (geteuid() == 0) GTEST_SKIP() << "root ignores directory permissions";
  const std::string dir = OutDir("readonly");
  const std::string path = dir + "/out.ppm";
  WriteImage(Image(2, 2), path);
  chmod(dir.c_str(), 0555);
  EXPECT_THROW(WriteImage(Image(3, 3), path), Error);
  chmod(dir.c_str(), 0755);
  EXPECT_EQ(ReadImage(path).width, 2);
  EXPECT_EQ(Entries(dir), std::vector<std::string>{"out.ppm"});
}

TEST(OutputSafety, SuccessReplacesTheFileAtomicallyAndKeepsItsMode) {
  const std::string dir = OutDir("replace");
  const std::string path = dir + "/out.png";
  WriteImage(Image(2, 2), path);
  chmod(path.c_str(), 0640);
  Image next(5, 3);
  next.rgb.assign(next.rgb.size(), 200);
  WriteImage(next, path);
  const Image back = ReadImage(path);
  EXPECT_EQ(back.width, 5);
  EXPECT_EQ(back.rgb, next.rgb);
  struct stat st {};
  ASSERT_EQ(stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0640u);
  EXPECT_EQ(Entries(dir), std::vector<std::string>{"out.png"});
}

TEST(OutputSafety, CliFailureLeavesNoOutputFile) {
  const std::string dir = OutDir("cli");
  const std::string out = dir + "/out.png";
  const std::string cmd = std::string(FASTSHADE_CLI) + " render " + Bad("huge_claim.ply") + " -o " + out +
                          " 2>/dev/null";
  EXPECT_NE(std::system(cmd.c_str()), 0);
  EXPECT_TRUE(Entries(dir).empty());
  const std::string budget = std::string(FASTSHADE_CLI) + " render " + std::string(FASTSHADE_TEST_DATA) +
                             "/models/cube.obj --max-triangles 3 --size 32x32 -o " + out + " 2>" + dir +
                             "/err.txt";
  EXPECT_NE(std::system(budget.c_str()), 0);
  std::ifstream in(dir + "/err.txt");
  std::string err((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_THAT(err, HasSubstr("more than the limit of 3"));
  EXPECT_EQ(Entries(dir), std::vector<std::string>{"err.txt"});
}

}  // namespace
}  // namespace fastshade
