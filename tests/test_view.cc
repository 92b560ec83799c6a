// The automatic camera's view (AutoView, UpAxis): where it stands, that the up turn moves
// positions exactly, and that a light turned with the view lights what is in view.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "fastshade/fastshade.h"
#include "test_scenes.h"

namespace fastshade {
namespace {

using scenes::MakeModel;
using scenes::UvSphere;

// A bent, squashed sphere off the origin with no symmetry under any of the turns, so
// that every axis and sign of the turn is told apart.
Mesh Slab() {
  Mesh m = UvSphere(12, 24);
  for (Vec3& p : m.positions)
    p = Vec3{p.x * 0.9f + 0.25f * p.z * p.z + 0.3f, p.y * 0.5f + 0.25f * p.x * p.x - 0.2f,
             p.z * 0.3f + 0.25f * p.y * p.y + 0.1f};
  m.normals.clear();
  ComputeSmoothNormals(m);
  return m;
}

Scene SceneOf(Mesh mesh) {
  Scene scene;
  scene.width = 160;
  scene.height = 120;
  scene.models = {MakeModel(std::move(mesh), "slab")};
  return scene;
}

// Pixels that differ from the background colour.
size_t CoveredPixels(const Image& image, Vec3 background) {
  const auto level = [](float c) { return uint8_t(std::lround(255 * std::clamp(c, 0.0f, 1.0f))); };
  const uint8_t bg[3] = {level(background.x), level(background.y), level(background.z)};
  size_t n = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const uint8_t* p = image.Pixel(x, y);
      n += p[0] != bg[0] || p[1] != bg[1] || p[2] != bg[2];
    }
  return n;
}

size_t DifferingBytes(const Image& a, const Image& b) {
  if (a.rgb.size() != b.rgb.size()) return std::max(a.rgb.size(), b.rgb.size());
  size_t n = 0;
  for (size_t i = 0; i < a.rgb.size(); ++i) n += a.rgb[i] != b.rgb[i];
  return n;
}

int MaxLevelDifference(const Image& a, const Image& b) {
  if (a.rgb.size() != b.rgb.size()) return 255;
  int worst = 0;
  for (size_t i = 0; i < a.rgb.size(); ++i) worst = std::max(worst, std::abs(a.rgb[i] - b.rgb[i]));
  return worst;
}

Vec3 ToEye(const Camera& c) { return Normalize(c.eye - c.target); }

// The up turn as its documented permutation, applied to the positions by hand: the turned
// copy rendered with +Y must give the picture of the original rendered with `up`. The
// world positions are the same floats, but the clip transform's sums run over the
// coordinates in another order (clipFromWorld * turn has the columns permuted), so a
// pixel may round to the next level: at most 1 level, on a few pixels.
TEST(View, UpTurnIsTheDocumentedPermutation) {
  struct Case {
    UpAxis up;
    Vec3 (*turn)(Vec3);
  };
  const Case cases[] = {
      {UpAxis::kPosZ,
       [](Vec3 p) {
         return Vec3{p.x, p.z, -p.y};
       }},
      {UpAxis::kNegZ,
       [](Vec3 p) {
         return Vec3{p.x, -p.z, p.y};
       }},
      {UpAxis::kPosX,
       [](Vec3 p) {
         return Vec3{-p.y, p.x, p.z};
       }},
      {UpAxis::kNegX,
       [](Vec3 p) {
         return Vec3{p.y, -p.x, p.z};
       }},
      {UpAxis::kNegY,
       [](Vec3 p) {
         return Vec3{p.x, -p.y, -p.z};
       }},
  };
  const Mesh slab = Slab();
  for (const Case& c : cases) {
    SCOPED_TRACE(ToString(c.up));
    Scene withUp = SceneOf(slab);
    withUp.up = c.up;
    Mesh turned = slab;
    for (Vec3& p : turned.positions) p = c.turn(p);
    for (Vec3& n : turned.normals) n = c.turn(n);
    const Scene byHand = SceneOf(turned);
    const Image a = Render(withUp), b = Render(byHand);
    EXPECT_LE(MaxLevelDifference(a, b), 1);
    EXPECT_LE(DifferingBytes(a, b), a.rgb.size() / 1000);
    EXPECT_GT(DifferingBytes(a, Render(SceneOf(slab))), 1000u);  // the turn changes the picture
  }
}

TEST(View, PresetsLookAlongTheirAxes) {
  struct Case {
    const char* preset;
    Vec3 toEye;
  };
  const float d = 1.0f / std::sqrt(3.0f);
  const Case cases[] = {{"front", {0, 0, 1}}, {"back", {0, 0, -1}},   {"left", {-1, 0, 0}}, {"right", {1, 0, 0}},
                        {"top", {0, 1, 0}},   {"bottom", {0, -1, 0}}, {"iso", {d, d, d}}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.preset);
    Scene scene = SceneOf(Slab());
    scene.view = *ParseViewPreset(c.preset);
    const Camera camera = AutoCamera(scene);
    const Vec3 e = ToEye(camera);
    EXPECT_NEAR(e.x, c.toEye.x, 1e-5f);
    EXPECT_NEAR(e.y, c.toEye.y, 1e-5f);
    EXPECT_NEAR(e.z, c.toEye.z, 1e-5f);
    // A usable up: far from the view direction, also at the poles.
    EXPECT_LT(std::abs(Dot(Normalize(camera.up), e)), 0.9f);
    const Image image = Render(scene);
    EXPECT_GT(CoveredPixels(image, scene.background), 1000u);
  }
  EXPECT_FALSE(ParseViewPreset("diagonal"));
}

TEST(View, DefaultIsTheThreeQuarterViewAndZoomDividesTheDistance) {
  Scene scene = SceneOf(Slab());
  const Camera base = AutoCamera(scene);
  scene.view = *ParseViewPreset("three-quarter");
  const Camera named = AutoCamera(scene);
  EXPECT_EQ(named.eye.x, base.eye.x);
  EXPECT_EQ(named.eye.y, base.eye.y);
  EXPECT_EQ(named.eye.z, base.eye.z);
  scene.view.zoom = 2;
  const Camera zoomed = AutoCamera(scene);
  const float far = std::sqrt(Dot(base.eye - base.target, base.eye - base.target));
  const float near = std::sqrt(Dot(zoomed.eye - zoomed.target, zoomed.eye - zoomed.target));
  EXPECT_NEAR(near / far, 0.5f, 1e-6f);
}

TEST(View, UpAxisNames) {
  EXPECT_EQ(ParseUpAxis("+Z"), UpAxis::kPosZ);
  EXPECT_EQ(ParseUpAxis("z"), UpAxis::kPosZ);
  EXPECT_EQ(ParseUpAxis("-x"), UpAxis::kNegX);
  EXPECT_FALSE(ParseUpAxis("W"));
  EXPECT_FALSE(ParseUpAxis("++Z"));
  EXPECT_FALSE(ParseUpAxis(""));
  for (const UpAxis up : {UpAxis::kPosX, UpAxis::kNegX, UpAxis::kPosY, UpAxis::kNegY, UpAxis::kPosZ, UpAxis::kNegZ})
    EXPECT_EQ(ParseUpAxis(ToString(up)), up);
}

// A sphere lit by a light that turns with the view looks the same from every side: the
// mean of its pixels from each preset within 2% of the default view's (the tessellation
// is all that differs), where a fixed world light leaves the back in the dark.
TEST(View, LightTurnedWithTheViewLightsTheSideInView) {
  auto meanOfSphere = [](const Scene& scene) {
    const Image image = Render(scene);
    const uint8_t* bg = image.Pixel(0, 0);  // the sphere is framed with a margin
    double sum = 0;
    size_t n = 0;
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x) {
        const uint8_t* p = image.Pixel(x, y);
        if (p[0] == bg[0] && p[1] == bg[1] && p[2] == bg[2]) continue;
        sum += p[0] + p[1] + p[2];
        ++n;
      }
    return sum / double(std::max<size_t>(n, 1));
  };
  Scene front = SceneOf(UvSphere(64, 128));
  const double reference = meanOfSphere(front);
  for (const char* preset : {"back", "left", "bottom", "top"}) {
    SCOPED_TRACE(preset);
    Scene scene = front;
    scene.view = *ParseViewPreset(preset);
    const double fixed = meanOfSphere(scene);
    for (DirectionalLight& light : scene.lights)
      light.direction = TurnWithView(light.direction, AutoView{}, scene.view);
    EXPECT_NEAR(meanOfSphere(scene), reference, 0.02 * reference);
    if (std::string(preset) != "top") {
      EXPECT_LT(fixed, 0.8 * reference);  // the fixed light misses it
    }
  }
  const Vec3 l{0.3f, 0.6f, 1.0f};
  const Vec3 same = TurnWithView(l, AutoView{}, AutoView{});
  EXPECT_EQ(same.x, l.x);
  EXPECT_EQ(same.y, l.y);
  EXPECT_EQ(same.z, l.z);
}

// Orthographic: two equal spheres, one twice as far from the camera as the other, cover
// the same number of pixels (perspective: the near one about four times as many), and
// the view's height at the target is the perspective one's, so the frame of the automatic
// camera and the zoom work alike.
TEST(View, OrthographicDrawsEqualSpheresAtEqualSizes) {
  Scene scene;
  scene.width = 200;
  scene.height = 100;
  scene.background = {0, 0, 0};
  scene.camera = Camera{{0, 0, 6}, {0, 0, 0}, {0, 1, 0}, 40, 0.1f, 50};
  Model nearSphere = MakeModel(UvSphere(24, 48, 0.5f), "near"), farSphere = MakeModel(UvSphere(24, 48, 0.5f), "far");
  nearSphere.transform.translate = {-1.2f, 0, 2};   // 4 from the eye
  farSphere.transform.translate = {1.2f, 0, -2};    // 8 from the eye
  scene.models = {nearSphere, farSphere};
  const auto covered = [&](const Scene& s, int x0, int x1) {
    const Image image = Render(s);
    size_t n = 0;
    for (int y = 0; y < image.height; ++y)
      for (int x = x0; x < x1; ++x) n += image.Pixel(x, y)[0] != 0 || image.Pixel(x, y)[1] != 0;
    return double(n);
  };
  const double nearPersp = covered(scene, 0, 100), farPersp = covered(scene, 100, 200);
  EXPECT_NEAR(nearPersp / farPersp, 4.0, 0.5);
  scene.projection = Projection::kOrthographic;
  const double nearOrtho = covered(scene, 0, 100), farOrtho = covered(scene, 100, 200);
  EXPECT_NEAR(nearOrtho / farOrtho, 1.0, 0.03);
  // The box is 2 * 6 * tan(20 deg) = 4.37 high: a sphere of diameter 1 spans 100 / 4.37
  // pixels, pi/4 * 22.9^2 = 411 of them.
  EXPECT_NEAR(nearOrtho, 411, 20);
  // The automatic camera frames the models in both.
  scene.camera.reset();
  EXPECT_GT(covered(scene, 0, 200), 0.5 * nearOrtho);
}

// A mirroring transform keeps the faces' fronts: the model scaled by (-1, 1, 1) is, bit
// for bit, the model mirrored by hand (x and the normals' x negated, each triangle's
// corners reversed), with back faces culled; and a non-uniform scale is the same as the
// positions scaled by hand with the normals by the inverse transpose.
TEST(View, MirroringAndNonUniformScaleMatchTheMeshChangedByHand) {
  for (ShadingModel model : {ShadingModel::kFlat, ShadingModel::kGouraud, ShadingModel::kPhong}) {
    SCOPED_TRACE(ToString(model));
    Scene scene = SceneOf(Slab());
    scene.camera = Camera{{0.5f, 0.8f, 3}, {0, 0, 0}, {0, 1, 0}, 40, 0.1f, 20};
    scene.shading.model = model;
    Scene byHand = scene;
    scene.models[0].transform.scale = {-1, 1, 1};
    Mesh& mesh = byHand.models[0].mesh;
    for (Vec3& p : mesh.positions) p.x = -p.x;
    for (Vec3& n : mesh.normals) n.x = -n.x;
    for (size_t t = 0; t < mesh.indices.size(); t += 3) std::swap(mesh.indices[t + 1], mesh.indices[t + 2]);
    const Image mirrored = Render(scene), expected = Render(byHand);
    EXPECT_EQ(DifferingBytes(mirrored, expected), 0u);
    EXPECT_GT(CoveredPixels(mirrored, scene.background), 2000u);

    scene.models[0].transform.scale = {2, 1, 0.5f};
    byHand = SceneOf(Slab());
    byHand.camera = scene.camera;
    byHand.shading.model = model;
    for (Vec3& p : byHand.models[0].mesh.positions) p = Vec3{p.x * 2, p.y, p.z * 0.5f};
    for (Vec3& n : byHand.models[0].mesh.normals) n = Normalize(Vec3{n.x * 0.5f, n.y, n.z * 2});
    EXPECT_LE(MaxLevelDifference(Render(scene), Render(byHand)), 1);
  }
}

TEST(View, Determinant3TellsAMirror) {
  EXPECT_EQ(Mat4::Scale({-1, 1, 1}).Determinant3(), -1.0);
  EXPECT_EQ(Mat4::Scale({2, 3, 0.5f}).Determinant3(), 3.0);
  EXPECT_NEAR(Mat4::RotateY(37).Determinant3(), 1.0, 1e-6);
  EXPECT_EQ(Mat4::Translate({5, 6, 7}).Determinant3(), 1.0);  // the translation is not linear
}

// The transform's matrix is the whole transform, as it is: a matrix equal to a
// translate-rotate-scale gives that transform's bytes; a projective last row is refused.
TEST(View, TransformMatrixIsUsedAsItIs) {
  Scene scene = SceneOf(Slab());
  scene.models[0].transform.translate = {0.3f, -0.2f, 0.1f};
  scene.models[0].transform.rotate_deg = {10, 20, 30};
  scene.models[0].transform.scale = {1.5f, 1, 0.8f};
  const Image trs = Render(scene);
  const Mat4 m = scene.models[0].transform.WorldFromObject();
  scene.models[0].transform = Transform{};
  scene.models[0].transform.matrix = m;
  EXPECT_EQ(DifferingBytes(Render(scene), trs), 0u);
  Mat4 projective = m;
  projective(3, 2) = 0.5f;
  scene.models[0].transform.matrix = projective;
  EXPECT_THROW(Render(scene), Error);
}

TEST(View, OutOfRangeViewsAreRefused) {
  Scene scene = SceneOf(Slab());
  scene.view.elevation_deg = 91;
  EXPECT_THROW(Render(scene), Error);
  scene.view = {};
  scene.view.zoom = 0;
  EXPECT_THROW(Render(scene), Error);
  scene.view.zoom = std::nanf("");
  EXPECT_THROW(Render(scene), Error);
  scene.view = {};
  scene.view.azimuth_deg = INFINITY;
  EXPECT_THROW(Render(scene), Error);
}

}  // namespace
}  // namespace fastshade
