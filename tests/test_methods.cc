// Every shading method of the registry (src/shade/methods.h) through the renderer: its name
// parses back to it and each model starts with its reference; its fallbacks stay in its
// model and a frame really runs them; its image lies within its stated error bound of the
// reference; every SIMD target writes what the scalar reference writes (the same bytes on
// the integer paths), and any thread count the same bytes. A method added to the registry
// is tested here without a line of this file changing.
#include <gtest/gtest.h>

#include <cctype>
#include <cstdio>
#include <string>
#include <tuple>
#include <vector>

#include "fastshade/fastshade.h"
#include "hwy/tests/hwy_gtest.h"
#include "shade/frame_shading.h"
#include "shade/methods.h"
#include "test_scenes.h"

namespace fastshade {
namespace {

using scenes::MaxDiff;
using shade::Info;
using shade::Method;
using shade::MethodInfo;

std::string NameOf(const MethodInfo& m) { return std::string(ToString(m.model)) + " " + std::string(m.name); }

Scene WithMethod(Scene s, const MethodInfo& m) {
  s.shading.model = m.model;
  s.shading.method = std::string(m.name);
  return s;
}

TEST(Registry, NamesParseBackAndEachModelStartsWithItsReference) {
  for (const shade::ShadingModelInfo& model : shade::kShadingModels) {
    EXPECT_EQ(ParseShadingModel(std::string(model.name)), model.model);
    EXPECT_EQ(ToString(model.model), model.name);
    const auto methods = shade::MethodsOf(model.model);
    ASSERT_FALSE(methods.empty()) << model.name;
    EXPECT_EQ(methods.front().bound.kind, shade::ErrorBoundKind::kReference) << model.name;
    EXPECT_EQ(shade::DefaultMethod(model.model), methods.front().id);
    std::vector<std::string> names;
    for (const MethodInfo& m : methods) {
      names.emplace_back(m.name);
      EXPECT_EQ(m.model, model.model);
      EXPECT_EQ(shade::FindMethod(model.model, m.name), m.id) << m.name;
      if (&m != &methods.front()) {
        EXPECT_NE(m.bound.kind, shade::ErrorBoundKind::kReference) << m.name;
      }
    }
    EXPECT_EQ(SupportedMethods(model.model), names);
    EXPECT_FALSE(shade::FindMethod(model.model, "no-such-method"));
  }
  // Every method belongs to exactly one model's list.
  size_t listed = 0;
  for (const shade::ShadingModelInfo& model : shade::kShadingModels) listed += shade::MethodsOf(model.model).size();
  EXPECT_EQ(listed, size_t(shade::kNumMethods));
}

TEST(Registry, FallbacksStayInTheModelAndNeedNoFallbackThemselves) {
  for (const MethodInfo& m : shade::kMethods) {
    const MethodInfo& p = Info(m.perspectiveFallback);
    EXPECT_EQ(p.model, m.model) << m.name;
    EXPECT_EQ(p.perspectiveFallback, p.id) << m.name << ": its perspective fallback falls back again";
    EXPECT_EQ(shade::ResolveMethod(m.id, true, 1), m.perspectiveFallback) << m.name;
    EXPECT_EQ(shade::ResolveMethod(m.id, false, 1), m.id) << m.name;
    if (m.maxLights > 0) {
      const MethodInfo& l = Info(m.manyLightsFallback);
      EXPECT_EQ(l.model, m.model) << m.name;
      EXPECT_EQ(l.maxLights, 0) << m.name;
      EXPECT_EQ(shade::ResolveMethod(m.id, false, m.maxLights), m.id) << m.name;
      EXPECT_EQ(shade::ResolveMethod(m.id, false, m.maxLights + 1), m.manyLightsFallback) << m.name;
    }
  }
}

// A frame of a method with a fallback renders exactly the fallback's image.
TEST(Registry, FramesRunTheFallbacks) {
  Scene perspective = scenes::SphereOnPlane(160, 120, ShadingModel::kPhong);
  perspective.shading.perspective_correct = true;
  perspective.shading.specular = "exact";
  Scene manyLights = scenes::SphereOnPlane(160, 120, ShadingModel::kPhong);
  manyLights.shading.specular = "exact";
  for (int i = 0; i < shade::kPhongMaxLights + 1; ++i)
    manyLights.lights.push_back({{0.2f * float(i) - 0.8f, 0.6f, 0.5f}, {0.08f, 0.08f, 0.1f}});
  int checked = 0;
  for (const MethodInfo& m : shade::kMethods) {
    if (m.perspectiveFallback != m.id) {
      EXPECT_EQ(Render(WithMethod(perspective, m)).rgb,
                Render(WithMethod(perspective, Info(m.perspectiveFallback))).rgb)
          << m.name;
      ++checked;
    }
    if (m.maxLights > 0 && int(manyLights.lights.size()) > m.maxLights) {
      EXPECT_EQ(Render(WithMethod(manyLights, m)).rgb, Render(WithMethod(manyLights, Info(m.manyLightsFallback))).rgb)
          << m.name;
      ++checked;
    }
  }
  EXPECT_GT(checked, 0);
}

// The scenes a method's bound is checked on: the standard scenes (teapot, sphere on a
// plane, bunny, exponents 30 to 1000) and large smooth triangles, where the blocked Phong
// methods take their cheap form, at the two tolerances.
std::vector<std::pair<std::string, Scene>> BoundScenes() {
  std::vector<std::pair<std::string, Scene>> s = scenes::StandardScenes();
  for (auto& named : scenes::LargeTriangleScenes()) s.push_back(named);
  Scene colored = scenes::SphereOnPlane(320, 240, ShadingModel::kPhong);
  scenes::PaintByPosition(colored);
  s.push_back({"colored sphere", colored});
  for (auto& [name, scene] : s) scene.shading.specular = "exact";  // the bound's own condition
  return s;
}

TEST(MethodBounds, EveryMethodWithinItsBoundOfItsReference) {
  for (const auto& [name, base] : BoundScenes()) {
    for (float tolerance : {1.0f / 255.0f, 4.0f / 255.0f}) {
      Scene scene = base;
      scene.shading.tolerance = tolerance;
      for (const shade::ShadingModelInfo& model : shade::kShadingModels) {
        const auto methods = shade::MethodsOf(model.model);
        const Image reference = Render(WithMethod(scene, methods.front()), {.threads = 2});
        for (const MethodInfo& m : methods) {
          const int bound = m.bound.LevelsAt(tolerance);
          if (bound < 0) continue;  // kNone: measured against Phong instead (test_highlights.cc)
          const int diff = MaxDiff(Render(WithMethod(scene, m), {.threads = 2}), reference);
          std::printf("%-18s tol %.4f %-26s max %d (bound %d)\n", name.c_str(), tolerance, NameOf(m).c_str(), diff,
                      bound);
          EXPECT_LE(diff, bound) << name << " " << NameOf(m) << " tolerance " << tolerance;
        }
      }
    }
  }
}

// The option sets every method runs under: plain, perspective-correct, two-sided with no
// culling, adaptive shading, all three, and vertex colours (Mesh::colors) with all three.
struct Mode {
  const char* name;
  bool perspective, twoSided, adaptive, colors = false;
};
constexpr Mode kModes[] = {{"plain", false, false, false},
                           {"perspective", true, false, false},
                           {"two-sided", false, true, false},
                           {"adaptive", false, false, true},
                           {"all", true, true, true},
                           {"colors", true, true, true, true}};

Scene ModeScene(const MethodInfo& m, const Mode& mode) {
  Scene s = WithMethod(scenes::SphereOnPlane(203, 151, m.model), m);  // not a multiple of the tile size
  s.shading.perspective_correct = mode.perspective;
  s.two_sided = mode.twoSided;
  if (s.two_sided) s.cull = CullMode::kNone;
  s.shading.adaptive = mode.adaptive;
  if (mode.colors) scenes::PaintByPosition(s);
  return s;
}

// Per compiled SIMD target and method (Highway's parametric tests: the target is set up and
// reset around each test, whatever it asserts).
class MethodPerTarget : public hwy::TestWithParamTargetAndT<int> {
 protected:
  const MethodInfo& method() { return shade::kMethods[GetParam()]; }
  int64_t target() { return std::get<0>(::testing::TestWithParam<std::tuple<int64_t, int>>::GetParam()); }
};
std::string MethodParamName(const ::testing::TestParamInfo<std::tuple<int64_t, int>>& info) {
  std::string name = std::string(hwy::TargetName(std::get<0>(info.param))) + "_" +
                     std::string(shade::kMethods[std::get<1>(info.param)].name);
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
}
INSTANTIATE_TEST_SUITE_P(Registry, MethodPerTarget,
                         ::testing::Combine(::testing::ValuesIn(hwy::SupportedAndGeneratedTargets()),
                                            ::testing::Range(0, shade::kNumMethods)),
                         MethodParamName);

// Flat and Gouraud are integer paths (the same float operations in the same order, then
// one rounding, or fixed point): bytes must match. Phong's pow differs by a level at most
// (Highway's exp/log against std::pow).
TEST_P(MethodPerTarget, WritesWhatTheScalarReferenceWrites) {
  const MethodInfo& m = method();
  const int allowed = m.model == ShadingModel::kPhong ? 1 : 0;
  for (const Mode& mode : kModes) {
    const Scene s = ModeScene(m, mode);
    const Image scalar = Render(s, {.threads = 2, .scalar_reference = true});
    const Image simd = Render(s, {.threads = 2});
    EXPECT_EQ(ActiveSimdTarget(), hwy::TargetName(target()));
    EXPECT_LE(MaxDiff(simd, scalar), allowed) << NameOf(m) << " " << mode.name;
  }
}

TEST(MethodThreads, SameBytesAtAnyThreadCount) {
  for (const MethodInfo& m : shade::kMethods)
    for (const Mode& mode : kModes) {
      const Scene s = ModeScene(m, mode);
      const Image one = Render(s, {.threads = 1});
      for (int threads : {2, 3, 8})
        EXPECT_EQ(Render(s, {.threads = threads}).rgb, one.rgb) << NameOf(m) << " " << mode.name << " " << threads;
    }
}

}  // namespace
}  // namespace fastshade
