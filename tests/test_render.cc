// Whole frames: analytic answers, determinism across threads, SIMD targets against the
// scalar reference, and the OpenGL conventions (culling, depth, clipping).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <thread>

#include "fastshade/fastshade.h"
#include "hwy/targets.h"
#include "test_scenes.h"

namespace fastshade {
namespace {

using scenes::MakeModel;
using scenes::SphereOnPlane;
using scenes::UvSphere;

// Sphere of radius 1 at the origin seen from +z; the analytic shading of the pixel whose
// centre ray hits it, or false for a miss or a pixel near the silhouette.
struct AnalyticSphere {
  Scene scene;
  FrameCamera frame;

  explicit AnalyticSphere(const Material& material) {
    scene.width = 320;
    scene.height = 240;
    scene.camera = Camera{{0, 0, 4}, {0, 0, 0}, {0, 1, 0}, 40, 0.5f, 20};
    scene.ambient = {0.2f, 0.2f, 0.2f};
    scene.lights = {{{0.4f, 0.5f, 0.8f}, {1, 1, 1}}};
    Model m = MakeModel(UvSphere(400, 800), "sphere");
    m.material = material;
    scene.models = {std::move(m)};
    scene.shading.model = ShadingModel::kPhong;
    frame = ComputeFrameCamera(scene);
  }

  bool Expected(int x, int y, Vec3* rgb) const {
    const Camera& c = *scene.camera;
    const double t = std::tan(c.fov_y * std::numbers::pi / 360.0);
    const double aspect = double(scene.width) / scene.height;
    // Ray through the pixel centre (view space = world space here: camera on +z axis).
    const double ndcX = (x + 0.5) / scene.width * 2 - 1, ndcY = 1 - (y + 0.5) / scene.height * 2;
    double d[3] = {ndcX * t * aspect, ndcY * t, -1};
    const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    for (double& v : d) v /= len;
    const double o[3] = {0, 0, 4};
    const double b = o[0] * d[0] + o[1] * d[1] + o[2] * d[2];
    const double disc = b * b - (16 - 1);
    if (disc <= 0) return false;
    const double hit = -b - std::sqrt(disc);
    const double n[3] = {o[0] + hit * d[0], o[1] + hit * d[1], o[2] + hit * d[2]};
    if (-(n[0] * d[0] + n[1] * d[1] + n[2] * d[2]) < 0.35) return false;  // near the silhouette
    const Vec3 N{float(n[0]), float(n[1]), float(n[2])};
    const Material& m = scene.models[0].material;
    const Vec3 L = Normalize(scene.lights[0].direction);
    const Vec3 H = Normalize(L + frame.toViewer);
    const double ndl = std::max(0.0, double(Dot(N, L))), ndh = std::max(0.0, double(Dot(N, H)));
    const double spec = std::pow(ndh, double(m.shininess));
    auto channel = [&](float ka, float kd, float ks) {
      return std::clamp(ka * 0.2 + kd * ndl + ks * spec, 0.0, 1.0);
    };
    *rgb = {float(channel(m.ambient.x, m.diffuse.x, m.specular.x)), float(channel(m.ambient.y, m.diffuse.y, m.specular.y)),
            float(channel(m.ambient.z, m.diffuse.z, m.specular.z))};
    return true;
  }

  // Max difference in 8-bit levels between the render and the closed form, over the
  // pixels away from the silhouette; also counts them.
  double MaxError(const Image& image, int* counted) const {
    double worst = 0;
    *counted = 0;
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x) {
        Vec3 e;
        if (!Expected(x, y, &e)) continue;
        ++*counted;
        const uint8_t* p = image.Pixel(x, y);
        for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(p[k] - 255.0 * e[k]));
      }
    return worst;
  }
};

TEST(Analytic, LambertSphereMatchesClosedForm) {
  Material m;
  m.ambient = m.diffuse = {0.7f, 0.5f, 0.3f};
  m.specular = {0, 0, 0};
  AnalyticSphere sphere(m);
  int counted = 0;
  const double err = sphere.MaxError(Render(sphere.scene), &counted);
  EXPECT_GT(counted, 15000);
  // round() of the exact value is within 0.5 of it; 1.0 is one 8-bit step (1/255).
  EXPECT_LE(err, 1.0) << "max error in 8-bit levels over " << counted << " pixels";
}

TEST(Analytic, PhongSphereMatchesClosedForm) {
  Material m;
  m.ambient = m.diffuse = {0.6f, 0.3f, 0.2f};
  m.specular = {0.5f, 0.5f, 0.5f};
  m.shininess = 32;
  AnalyticSphere sphere(m);
  int counted = 0;
  const double err = sphere.MaxError(Render(sphere.scene), &counted);
  EXPECT_GT(counted, 15000);
  EXPECT_LE(err, 1.0) << "max error in 8-bit levels over " << counted << " pixels";
}

// Every method of every shading model under every option set, per SIMD target and at any
// thread count: test_methods.cc.

// One triangle in the plane z = zPlane facing +z (CCW seen from the camera on +z).
Model FacingTriangle(float zPlane, float size, bool clockwise, Vec3 color) {
  Mesh mesh;
  mesh.positions = {{-size, -size, zPlane}, {size, -size, zPlane}, {0, size, zPlane}};
  if (clockwise) std::swap(mesh.positions[1], mesh.positions[2]);
  mesh.normals.assign(3, {0, 0, 1});
  mesh.indices = {0, 1, 2};
  Model m = MakeModel(std::move(mesh), "triangle");
  m.material.ambient = color;
  m.material.diffuse = m.material.specular = {0, 0, 0};
  return m;
}

Scene FlatTestScene() {
  Scene s;
  s.width = 64;
  s.height = 64;
  s.camera = Camera{{0, 0, 3}, {0, 0, 0}, {0, 1, 0}, 60, 0.1f, 10};
  s.ambient = {1, 1, 1};
  s.background = {0, 0, 0};
  s.shading.model = ShadingModel::kFlat;
  return s;
}

// fastshade render starts the worker threads on a thread of its own while it loads: the
// pool's start may run beside a render (and beside other starts), and the image is the
// same bytes as without it.
TEST(StartWorkerThreads, MayRunBesideARender) {
  const Scene s = SphereOnPlane(203, 151, ShadingModel::kPhong);
  const Image reference = Render(s, {.threads = 1});
  std::thread first(StartWorkerThreads), second(StartWorkerThreads);
  const Image image = Render(s);
  first.join();
  second.join();
  EXPECT_EQ(image.rgb, reference.rgb);
  StartWorkerThreads();  // once more, with the threads running: returns
  EXPECT_EQ(Render(s).rgb, reference.rgb);
}

TEST(Conventions, CounterClockwiseIsFrontAndBackFacesAreCulled) {
  Scene s = FlatTestScene();
  s.models = {FacingTriangle(0, 0.5f, false, {1, 0, 0})};
  EXPECT_EQ(Render(s).Pixel(32, 32)[0], 255);
  s.models = {FacingTriangle(0, 0.5f, true, {1, 0, 0})};
  EXPECT_EQ(Render(s).Pixel(32, 32)[0], 0) << "a clockwise triangle is a back face";
  s.cull = CullMode::kNone;
  EXPECT_EQ(Render(s).Pixel(32, 32)[0], 255);
}

TEST(Conventions, DepthTestLessNearestWinsFirstWinsTies) {
  Scene s = FlatTestScene();
  const Model nearRed = FacingTriangle(0.5f, 0.5f, false, {1, 0, 0});
  const Model farGreen = FacingTriangle(-0.5f, 0.8f, false, {0, 1, 0});
  s.models = {farGreen, nearRed};
  EXPECT_EQ(Render(s).Pixel(32, 32)[0], 255);
  s.models = {nearRed, farGreen};
  EXPECT_EQ(Render(s).Pixel(32, 32)[0], 255);
  // Same plane: the first drawn wins.
  s.models = {FacingTriangle(0, 0.5f, false, {0, 0, 1}), FacingTriangle(0, 0.5f, false, {1, 0, 0})};
  const Image img = Render(s);
  EXPECT_EQ(img.Pixel(32, 32)[2], 255);
  EXPECT_EQ(img.Pixel(32, 32)[0], 0);
}

TEST(Conventions, RowZeroIsTheTop) {
  Scene s = FlatTestScene();
  Model m = FacingTriangle(0, 0.5f, false, {1, 1, 1});
  m.transform.translate = {0, 0.9f, 0};  // up in world space
  s.models = {m};
  const Image img = Render(s);
  int top = 0, bottom = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) (y < 32 ? top : bottom) += img.Pixel(x, y)[0] > 0;
  EXPECT_GT(top, 50);
  EXPECT_EQ(bottom, 0);
}

TEST(Conventions, GroundCrossingNearPlaneAndHugeTrianglesFillTheView) {
  // A ground plane far larger than the view, crossing the near plane and the guard band:
  // every pixel below the horizon is ground, every pixel above is background.
  Scene s = FlatTestScene();
  s.width = 160;
  s.height = 120;
  s.camera = Camera{{0, 1, 0}, {0, 1, -10}, {0, 1, 0}, 60, 0.1f, 1e5f};
  Mesh ground = scenes::GroundPlane(1e4f, 1);
  Model m = MakeModel(std::move(ground), "ground");
  m.material.ambient = {1, 1, 1};
  s.models = {m};
  const Image img = Render(s);
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      // The horizon is at the image centre row (camera looks horizontally).
      if (y < 59) {
        ASSERT_EQ(img.Pixel(x, y)[0], 0) << x << "," << y;
      } else if (y > 61) {
        ASSERT_EQ(img.Pixel(x, y)[0], 255) << x << "," << y;
      }
    }
}

TEST(Conventions, LargestImageSideRendersExactly) {
  // 16384 pixels wide: the fixed-point range and the guard band at the size limit. A
  // triangle facing the camera must cover a contiguous run of every row it spans, with
  // the same coverage through the tile workers at 1 and 2 threads.
  Scene s = FlatTestScene();
  s.width = kMaxImageSide;
  s.height = 16;
  s.camera = Camera{{0, 0, 3}, {0, 0, 0}, {0, 1, 0}, 2, 0.1f, 10};
  s.models = {FacingTriangle(0, 1.0f, false, {1, 1, 1})};
  const Image a = Render(s, {.threads = 1});
  EXPECT_EQ(a.rgb, Render(s, {.threads = 2}).rgb);
  int rowsCovered = 0;
  for (int y = 0; y < s.height; ++y) {
    int first = -1, last = -1, count = 0;
    for (int x = 0; x < s.width; ++x)
      if (a.Pixel(x, y)[0] == 255) {
        if (first < 0) first = x;
        last = x;
        ++count;
      }
    if (count == 0) continue;
    ++rowsCovered;
    EXPECT_EQ(count, last - first + 1) << "row " << y << " has a hole";
    EXPECT_LT(first, s.width / 2);
    EXPECT_GE(last, s.width / 2);
  }
  EXPECT_EQ(rowsCovered, s.height);
}

TEST(Conventions, TwoSidedLightsBackFaces) {
  Scene s = FlatTestScene();
  s.ambient = {0, 0, 0};
  s.lights = {{{0, 0, 1}, {1, 1, 1}}};  // toward the camera
  Model m = FacingTriangle(0, 0.5f, true, {0, 0, 0});  // back face toward the camera
  m.material.diffuse = {1, 1, 1};
  s.models = {m};
  s.cull = CullMode::kNone;
  EXPECT_EQ(Render(s).Pixel(32, 32)[0], 0) << "one-sided: the back face's normal points away from the light";
  s.two_sided = true;
  EXPECT_EQ(Render(s).Pixel(32, 32)[0], 255);
}

TEST(Validation, BadScenesThrowClearErrors) {
  Scene s = SphereOnPlane(64, 64, ShadingModel::kPhong);
  s.width = 0;
  EXPECT_THROW(Render(s), Error);
  s.width = kMaxImageSide + 1;
  EXPECT_THROW(Render(s), Error);
  s.width = 64;
  s.shading.method = "nonsense";
  try {
    Render(s);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("nonsense"), std::string::npos);
  }
  s.shading.method.clear();
  s.models[0].mesh.indices.push_back(100000);
  s.models[0].mesh.indices.push_back(0);
  s.models[0].mesh.indices.push_back(1);
  EXPECT_THROW(Render(s), Error);
}

TEST(Render, EmptySceneIsBackground) {
  Scene s = FlatTestScene();
  s.background = {0.2f, 0.4f, 0.6f};
  const Image img = Render(s);
  EXPECT_EQ(img.Pixel(10, 10)[0], 51);
  EXPECT_EQ(img.Pixel(10, 10)[1], 102);
  EXPECT_EQ(img.Pixel(10, 10)[2], 153);
}

}  // namespace
}  // namespace fastshade
