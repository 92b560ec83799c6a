// The accelerated Phong methods of METHODS.md §6–§8 (the registry's Phong methods after
// exact): that they take their cheap form where they can, the default specular evaluator's
// tolerance adding to theirs, SIMD targets against the scalar reference on large smooth
// triangles (for slerp: the closed form), the recurrence's drift over 16384 pixels,
// degenerate normals, and the bounds that decide a block. Each method's bound against exact
// on the standard scenes: test_methods.cc.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "fastshade/fastshade.h"
#include "hwy/targets.h"
#include "hwy/tests/hwy_gtest.h"
#include "shade/lighting.h"
#include "shade/methods.h"
#include "shade/phong_blocks.h"
#include "test_scenes.h"

namespace fastshade {
namespace {

using shade::PhongEnd;
using shade::Method;
using scenes::MaxDiff;
using scenes::Psnr;

// The Phong methods measured against exact: all but the reference.
std::vector<std::string> AcceleratedMethods() {
  std::vector<std::string> names;
  for (const shade::MethodInfo& m : shade::MethodsOf(ShadingModel::kPhong))
    if (m.bound.kind != shade::ErrorBoundKind::kReference) names.emplace_back(m.name);
  return names;
}
const std::vector<std::string> kMethods = AcceleratedMethods();

// The blocked methods: those that spend the tolerance (the registry's kTolerance bound).
std::vector<Method> BlockedMethods() {
  std::vector<Method> methods;
  for (const shade::MethodInfo& m : shade::MethodsOf(ShadingModel::kPhong))
    if (m.bound.kind == shade::ErrorBoundKind::kTolerance) methods.push_back(m.id);
  return methods;
}

using scenes::LargeTriangleScenes;

std::vector<std::pair<std::string, Scene>> AllScenes() {
  std::vector<std::pair<std::string, Scene>> s = scenes::StandardScenes();
  for (auto& named : LargeTriangleScenes()) s.push_back(named);
  return s;
}

// The share of span pixels the blocked methods took from block ends in one render.
double CheapShare(const Scene& scene) {
  shade::PhongCounters& c = shade::GetPhongCounters();
  c.Reset();
  Render(scene, {.threads = 2});
  const double all = double(c.cheapPixels + c.exactPixels);
  return all > 0 ? double(c.cheapPixels) / all : 0.0;
}

// The methods must actually take their cheap form where the surface is smooth, and more of
// it as the tolerance grows; otherwise the bound of every method against its reference
// (test_methods.cc, MethodBounds) would test `exact` against itself.
TEST(PhongMethods, TakeTheCheapFormOnLargeSmoothTriangles) {
  Scene scene = LargeTriangleScenes()[0].second;
  scene.shading.specular = "exact";
  for (Method m : BlockedMethods()) {
    const std::string method(shade::Info(m).name);
    scene.shading.method = method;
    scene.shading.tolerance = 1.0f / 255.0f;
    const double tight = CheapShare(scene);
    scene.shading.tolerance = 8.0f / 255.0f;
    const double loose = CheapShare(scene);
    std::printf("%-18s cheap share %.1f%% at 1/255, %.1f%% at 8/255\n", method.c_str(), 100 * tight, 100 * loose);
    EXPECT_GT(tight, 0.2) << method;
    EXPECT_GE(loose, tight) << method;
  }
}

// With the default evaluator (auto for the accelerated methods) the two tolerances add.
TEST(PhongMethods, DefaultSpecularAddsItsTolerance) {
  for (auto& [name, base] : AllScenes()) {
    const Image exact = Render(base, {.threads = 2});
    for (const std::string& method : kMethods) {
      Scene scene = base;
      scene.shading.method = method;
      EXPECT_LE(MaxDiff(Render(scene, {.threads = 2}), exact), 2) << name << " " << method;
    }
  }
}

// Per compiled SIMD target (Highway's parametric tests: the target is set up and reset
// around each test, whatever it asserts).
class PhongPerTarget : public hwy::TestWithParamTarget {};
HWY_TARGET_INSTANTIATE_TEST_SUITE_P(PhongPerTarget);

// Against the scalar reference, which shades the same blocks one pixel at a time (slerp by
// the closed form, so this also holds the recurrence to it), on large smooth triangles.
TEST_P(PhongPerTarget, AgreesWithScalarReference) {
  std::vector<std::pair<std::string, Scene>> scenes = LargeTriangleScenes();
  scenes.push_back({"sphere-on-plane", scenes::SphereOnPlane(320, 240, ShadingModel::kPhong)});
  for (auto& [name, base] : scenes)
    for (const std::string& method : kMethods) {
      Scene scene = base;
      scene.shading.method = method;
      scene.shading.specular = "exact";
      const Image simd = Render(scene, {.threads = 2});
      const Image scalar = Render(scene, {.threads = 2, .scalar_reference = true});
      EXPECT_LE(MaxDiff(simd, scalar), 1) << name << " " << method;
    }
}

TEST(PhongMethods, SameBytesAtAnyThreadCount) {
  for (auto& [name, base] : LargeTriangleScenes())
    for (const std::string& method : kMethods) {
      Scene scene = base;
      scene.shading.method = method;
      const Image one = Render(scene, {.threads = 1});
      for (int threads : {2, 3, 8}) EXPECT_EQ(Render(scene, {.threads = threads}).rgb, one.rgb) << name << " " << method;
    }
}

// ---- the slerp recurrence ----

PhongEnd UnitEnd(int x, Vec3 n, const shade::FrameLight& light) {
  PhongEnd e;
  e.x = x;
  e.n = Normalize(n);
  e.len = 1;
  e.ndl[0] = Dot(e.n, light.L);
  e.ndh[0] = Dot(e.n, light.H);
  return e;
}

// §8's recurrence over one 16384-pixel run, re-seeded at the interval the material's bounds
// set, against the closed-form slerp: the shaded bytes within 1 on every target.
TEST_P(PhongPerTarget, SlerpRecurrenceDriftsLessThanOneLevelOver16384Pixels) {
  constexpr int kLength = 16384;
  const Vec3 L = Normalize({0.3f, 0.5f, 0.8f});
  const shade::FrameLight light{L, Normalize(L + Vec3{0, 0, 1}), {1, 1, 1}};
  std::vector<float> ndl(kLength + 64), ndh(kLength + 64);
  {
    for (float shininess : {1.0f, 64.0f, 1000.0f})
      for (Vec3 b : {Vec3{0.2f, 0.45f, 0.87f}, Vec3{-0.6f, 0.1f, 0.8f}, Vec3{0.3f, 0.5f, 0.8f}}) {
        const shade::FrameMaterial m{{0.1f, 0.1f, 0.1f}, {0.6f, 0.6f, 0.6f}, {0.4f, 0.4f, 0.4f}, shininess,
                                     shade::MakeSpecular(shade::SpecularKind::kExact, 0, shininess)};
        const shade::PhongMaterialBounds bounds = shade::MakePhongMaterialBounds(m, &light, 1, 1.0f / 255.0f);
        const PhongEnd a = UnitEnd(0, {-0.5f, 0.3f, 0.8f}, light), e = UnitEnd(kLength - 1, b, light);
        shade::SlerpRecurrenceDots(a, e, light, bounds.slerpReseedSteps, ndl.data(), ndh.data());
        const shade::SlerpBasis basis = shade::MakeSlerpBasis(a.n, e.n, kLength - 1);
        int worst = 0;
        double worstDot = 0;
        for (int t = 0; t < kLength; ++t) {
          const float refL = shade::SlerpDot(basis, L, t), refH = shade::SlerpDot(basis, light.H, t);
          worstDot = std::max({worstDot, double(std::abs(ndl[t] - refL)), double(std::abs(ndh[t] - refH))});
          const uint32_t got = shade::PackColor(shade::BlinnPhongFromDots(m, &light, 1, &ndl[t], &ndh[t], true));
          const uint32_t want = shade::PackColor(shade::BlinnPhongFromDots(m, &light, 1, &refL, &refH, true));
          for (int ch = 0; ch < 24; ch += 8)
            worst = std::max(worst, std::abs(int((got >> ch) & 255) - int((want >> ch) & 255)));
          ASSERT_TRUE(std::isfinite(ndl[t]) && std::isfinite(ndh[t])) << t;
        }
        std::printf("%-8s n=%-5g reseed every %4d steps: max dot error %.2e, max %d levels\n",
                    ActiveSimdTarget().c_str(), shininess, bounds.slerpReseedSteps, worstDot, worst);
        EXPECT_LE(worst, 1) << " n=" << shininess;
      }
  }
}

// Equal ends: the recurrence is constant (2·cos 0·x − x = x), no NaN from the zero angle.
TEST(SlerpRecurrence, EqualNormalsStayConstant) {
  const Vec3 L = Normalize({0.3f, 0.5f, 0.8f});
  const shade::FrameLight light{L, Normalize(L + Vec3{0, 0, 1}), {1, 1, 1}};
  const PhongEnd a = UnitEnd(0, {0.1f, 0.2f, 0.9f}, light), b = UnitEnd(999, {0.1f, 0.2f, 0.9f}, light);
  std::vector<float> ndl(1000 + 64), ndh(1000 + 64);
  shade::SlerpRecurrenceDots(a, b, light, 1 << 20, ndl.data(), ndh.data());
  for (int t = 0; t < 1000; ++t) {
    EXPECT_NEAR(ndl[t], a.ndl[0], 1e-6f) << t;
    EXPECT_NEAR(ndh[t], a.ndh[0], 1e-6f) << t;
  }
}

// ---- the block bounds ----

shade::PhongSpanContext Context(Method method, const shade::FrameMaterial& m,
                                const shade::PhongMaterialBounds& b, const shade::FrameLight* light) {
  shade::PhongSpanContext c;
  c.method = method;
  c.material = &m;
  c.bounds = &b;
  c.lights = light;
  c.numLights = 1;
  return c;
}

TEST(PhongBlocks, BoundsRefuseWhatTheyCannotBound) {
  const Vec3 L = Normalize({0.3f, 0.5f, 0.8f});
  const shade::FrameLight light{L, Normalize(L + Vec3{0, 0, 1}), {1, 1, 1}};
  const shade::FrameMaterial m{{0.1f, 0.1f, 0.1f}, {0.6f, 0.6f, 0.6f}, {0.4f, 0.4f, 0.4f}, 64,
                               shade::MakeSpecular(shade::SpecularKind::kExact, 0, 64)};
  const shade::PhongMaterialBounds b = shade::MakePhongMaterialBounds(m, &light, 1, 1.0f / 255.0f);
  for (Method method : BlockedMethods()) {
    const shade::PhongSpanContext c = Context(method, m, b, &light);
    auto end = [&](int x, Vec3 n) { return shade::EvalPhongEnd(c, x, n); };
    // Equal normals: nothing to interpolate, any method is exact.
    EXPECT_TRUE(shade::AcceptPhongBlock(c, end(0, {0, 0, 1}), end(63, {0, 0, 1})));
    // Opposite normals (the linear normal passes through zero) and a zero end: exact.
    EXPECT_FALSE(shade::AcceptPhongBlock(c, end(0, {0, 0.2f, 1}), end(63, {0, -0.2f, -1})));
    EXPECT_FALSE(shade::AcceptPhongBlock(c, end(0, {0, 0, 0}), end(63, {0, 0, 1})));
    // A quarter turn across the highlight (H lies between the ends): too far to bound.
    EXPECT_FALSE(shade::AcceptPhongBlock(c, end(0, Normalize(light.H + Vec3{0.7f, 0, 0})),
                                         end(63, Normalize(light.H - Vec3{0.7f, 0, 0}))));
    // One pixel is its own end.
    EXPECT_TRUE(shade::AcceptPhongBlock(c, end(5, {0.3f, 0, 1}), end(5, {0.3f, 0, 1})));
  }
  // A small turn far from the highlight and the light passes for every method.
  const Vec3 away = Normalize(Vec3{-1, -1, 0.2f});
  for (Method method : BlockedMethods()) {
    const shade::PhongSpanContext c = Context(method, m, b, &light);
    EXPECT_TRUE(shade::AcceptPhongBlock(c, shade::EvalPhongEnd(c, 0, away),
                                        shade::EvalPhongEnd(c, 63, Normalize(away + Vec3{0, 0, 0.01f}))))
        << int(method);
  }
}

// Degenerate normals through the whole renderer: equal, opposite and zero vertex normals on
// triangles large enough for whole blocks, and one-pixel spans: finite, within 1 of exact.
TEST(PhongMethods, DegenerateNormalsRenderAsExact) {
  Mesh mesh;
  mesh.positions = {{-1, -1, 0}, {1, -1, 0}, {0, 1, 0},         // equal normals
                    {-1, -1, 0.1f}, {1, -1, 0.1f}, {0, 1, 0.1f},  // opposite normals at two vertices
                    {-1, -1, 0.2f}, {1, -1, 0.2f}, {0, 1, 0.2f},  // a zero normal
                    {-1, 0.5f, 0.3f}, {1, 0.5f, 0.3f}, {1, 0.504f, 0.3f}};  // a sliver: one-pixel spans
  mesh.normals = {{0, 0, 1},  {0, 0, 1},    {0, 0, 1},  {0.6f, 0, 0.8f}, {-0.6f, 0, -0.8f}, {0, 0, 1},
                  {0, 0, 0},  {0, 0.3f, 1}, {0.3f, 0, 1}, {0, 0, 1},      {0.5f, 0, 1},      {0, 0.5f, 1}};
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 3; ++k) mesh.indices.push_back(uint32_t(3 * i + k));
  for (int tri = 0; tri < 4; ++tri) {
    Scene scene;
    scene.width = 320, scene.height = 320;
    scene.camera = Camera{{0, 0, 3}, {0, 0, 0}, {0, 1, 0}, 45, 0.1f, 10};
    Mesh one;
    for (int k = 0; k < 3; ++k) {
      one.positions.push_back(mesh.positions[3 * tri + k]);
      one.normals.push_back(mesh.normals[3 * tri + k]);
      one.indices.push_back(uint32_t(k));
    }
    scene.models = {scenes::MakeModel(one, "triangle")};
    scene.shading.model = ShadingModel::kPhong;
    scene.shading.specular = "exact";
    scene.cull = CullMode::kNone;
    const Image exact = Render(scene, {.threads = 2});
    for (const std::string& method : kMethods) {
      scene.shading.method = method;
      EXPECT_LE(MaxDiff(Render(scene, {.threads = 2}), exact), 1) << "triangle " << tri << " " << method;
      EXPECT_LE(MaxDiff(Render(scene, {.threads = 2, .scalar_reference = true}), exact), 1)
          << "triangle " << tri << " " << method << " (scalar)";
    }
  }
}

}  // namespace
}  // namespace fastshade
