// The specular power evaluators (src/shade/specular.h, docs/SPECULAR.md): the error table
// against an independent long-double computation, each evaluator within its bound, auto
// within its tolerance, SIMD on every target against the scalar form, and whole images
// against exact pow.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "fastshade/fastshade.h"
#include "hwy/targets.h"
#include "hwy/tests/hwy_gtest.h"
#include "shade/specular.h"
#include "test_scenes.h"

namespace fastshade {
namespace {

using shade::SpecularEval;
using shade::SpecularKind;

const std::vector<double> kTableN = {1, 2, 4, 8, 16, 32, 64, 128, 256, 512, 1000};

struct Case {
  SpecularKind kind;
  int param;
};

// Every evaluator and parameter of the table, listed here independently of the table code.
std::vector<Case> TableCases() {
  std::vector<Case> c = {{SpecularKind::kExact, 0}, {SpecularKind::kSchlick, 0}, {SpecularKind::kPoly2, 0},
                         {SpecularKind::kPoly3, 0}};
  for (int k : {1, 2, 3, 4, 6, 8}) c.push_back({SpecularKind::kCosK, k}), c.push_back({SpecularKind::kSchlickK, k});
  for (int j = 1; j <= 10; ++j) c.push_back({SpecularKind::kLyon, j});
  return c;
}

std::string Name(const Case& c, double n) {
  return std::string(shade::ToString(c.kind)) + ":" + std::to_string(c.param) + " n=" + std::to_string(n);
}

// ---- the independent computation: the formulas of METHODS.md §5 in long double ----
using LD = long double;

LD ApproxLD(const Case& c, LD n, LD t) {
  const LD pi = std::numbers::pi_v<LD>;
  switch (c.kind) {
    case SpecularKind::kExact: return std::pow(t, n);
    case SpecularKind::kCosK: {
      const LD x = std::sqrt(n / c.param) * std::acos(t);
      if (x >= pi / 2) return 0;
      LD v = 1;
      for (int i = 0; i < c.param; ++i) v *= std::cos(x);
      return v;
    }
    case SpecularKind::kSchlick: return t <= 0 ? 0 : t / (n - n * t + t);
    case SpecularKind::kSchlickK: {
      const LD m = n / c.param;
      const LD u = t <= 0 ? 0 : t / (m - m * t + t);
      LD v = 1;
      for (int i = 0; i < c.param; ++i) v *= u;
      return v;
    }
    case SpecularKind::kPoly2: {
      const LD u = std::max<LD>(0, 1 - n * (1 - t) / 2);
      return u * u;
    }
    case SpecularKind::kPoly3: {
      const LD u = std::max<LD>(0, 1 - n * (1 - t) / 3);
      return u * u * u;
    }
    case SpecularKind::kLyon: {
      const LD K = std::ldexp(LD(1), c.param);
      LD u = std::max<LD>(0, 1 - n * (1 - t) / K);
      for (int i = 0; i < c.param; ++i) u *= u;
      return u;
    }
  }
  return 0;
}

struct Independent {
  LD maxAbs = 0, rms = 0, integralRel = 0;
};

// Uniform grid of 2^15 intervals over [0, π/2]; the max refined by a 4000-point rescan of
// the two cells around the best grid point; integrals by the trapezoid rule on the grid.
Independent ComputeIndependent(const Case& c, LD n) {
  constexpr int kM = 1 << 15;
  const LD h = std::numbers::pi_v<LD> / 2 / kM;
  auto err = [&](LD g) {
    const LD t = std::cos(g);
    return ApproxLD(c, n, t) - std::pow(t, n);
  };
  Independent r;
  LD sq = 0, lobe = 0;
  int best = 0;
  for (int i = 0; i <= kM; ++i) {
    const LD g = h * i, t = std::cos(g);
    const LD a = ApproxLD(c, n, t), e = a - std::pow(t, n);
    const LD w = (i == 0 || i == kM) ? 0.5L : 1.0L;
    sq += w * e * e;
    lobe += w * a * std::sin(g);
    if (std::abs(e) > r.maxAbs) r.maxAbs = std::abs(e), best = i;
  }
  const LD lo = h * std::max(0, best - 1), hi = h * std::min(kM, best + 1);
  for (int i = 0; i <= 4000; ++i) r.maxAbs = std::max(r.maxAbs, std::abs(err(lo + (hi - lo) * i / 4000)));
  r.rms = std::sqrt(sq * h / (std::numbers::pi_v<LD> / 2));
  r.integralRel = lobe * h * (n + 1) - 1;
  return r;
}

TEST(Specular, TableAgreesWithIndependentComputation) {
  struct Job {
    Case c;
    double n;
    shade::SpecularErrors table;
    Independent ind;
  };
  std::vector<Job> jobs;
  for (const Case& c : TableCases())
    for (double n : kTableN) jobs.push_back({c, n, {}, {}});
  tbb::parallel_for(size_t(0), jobs.size(), [&](size_t i) {
    Job& j = jobs[i];
    j.table = shade::MeasureSpecularErrors(shade::MakeSpecular(j.c.kind, j.c.param, float(j.n)), j.n);
    j.ind = ComputeIndependent(j.c, j.n);
  });
  double worst = 0;
  for (const Job& j : jobs) {
    SCOPED_TRACE(Name(j.c, j.n));
    EXPECT_NEAR(j.table.maxAbs, double(j.ind.maxAbs), 1e-4);
    EXPECT_NEAR(j.table.rms, double(j.ind.rms), 1e-4);
    EXPECT_NEAR(j.table.integralRel, double(j.ind.integralRel), 1e-4);
    worst = std::max({worst, std::abs(j.table.maxAbs - double(j.ind.maxAbs)), std::abs(j.table.rms - double(j.ind.rms)),
                      std::abs(j.table.integralRel - double(j.ind.integralRel))});
  }
  std::printf("table vs independent long double: worst difference %.3g over %zu rows\n", worst, jobs.size());
  // The numbers METHODS.md §5a quotes: cosk max abs error at n = 64 and 1000.
  auto cosk = [](int k, double n) {
    return shade::MeasureSpecularErrors(shade::MakeSpecular(SpecularKind::kCosK, k, float(n)), n).maxAbs;
  };
  EXPECT_NEAR(cosk(1, 64), 0.289, 0.001);
  EXPECT_NEAR(cosk(3, 64), 0.067, 0.001);
  EXPECT_NEAR(cosk(1, 1000), 0.291, 0.001);
  EXPECT_NEAR(cosk(3, 1000), 0.070, 0.001);
}

// A dense γ grid as the renderer's floats t = cos γ, with t^n in double for each.
struct DenseGrid {
  std::vector<float> t;
  std::vector<double> exact;
  DenseGrid(double n, int points = 50000) {
    for (int i = 0; i <= points; ++i) {
      t.push_back(float(std::cos(std::numbers::pi / 2 * i / points)));
      exact.push_back(std::pow(double(t.back()), n));
    }
  }
};

// Max |f(t) − t^n| over the grid, f the float scalar evaluator (simd = false) or the
// dispatched SIMD one.
double FloatMaxError(const SpecularEval& e, const DenseGrid& g, bool simd) {
  std::vector<float> out(g.t.size());
  if (simd) shade::EvalSpecularSimd(e, g.t.data(), out.data(), g.t.size());
  else
    for (size_t i = 0; i < g.t.size(); ++i) out[i] = shade::EvalSpecular(e, g.t[i]);
  double worst = 0;
  for (size_t i = 0; i < g.t.size(); ++i) worst = std::max(worst, std::abs(double(out[i]) - g.exact[i]));
  return worst;
}

TEST(Specular, EveryEvaluatorMeetsItsStatedBound) {
  const std::vector<Case> cases = TableCases();
  tbb::parallel_for(size_t(0), kTableN.size(), [&](size_t ni) {
    const double n = kTableN[ni];
    const DenseGrid grid(n);
    for (const Case& c : cases) {
      SCOPED_TRACE(Name(c, n));
      const SpecularEval e = shade::MakeSpecular(c.kind, c.param, float(n));
      // The table's bound, plus what float rounding may add (SpecularFloatSlack).
      const double bound = shade::MeasureSpecularErrors(e, n).maxAbs + shade::SpecularFloatSlack(e);
      EXPECT_LE(FloatMaxError(e, grid, false), bound);
      EXPECT_LE(FloatMaxError(e, grid, true), bound);
    }
  });
}

TEST(Specular, AutoNeverExceedsItsTolerance) {
  std::vector<double> ns = kTableN;
  for (double n : {0.5, 1.5, 3.7, 10.0, 45.3, 100.0, 200.0, 333.3, 700.0, 1500.0, 5000.0}) ns.push_back(n);
  tbb::parallel_for(size_t(0), ns.size(), [&](size_t ni) {
    const double n = ns[ni];
    const DenseGrid grid(n);
    for (float tol : {1.0f / 255, 1.0f / 1024, 0.01f, 0.05f, 0.2f}) {
      const SpecularEval e = shade::ChooseAutoSpecular(float(n), tol);
      SCOPED_TRACE(std::string(shade::ToString(e.kind)) + ":" + std::to_string(e.param) + " n=" + std::to_string(n) +
                   " tol=" + std::to_string(tol));
      EXPECT_LE(FloatMaxError(e, grid, false), tol);
      EXPECT_LE(FloatMaxError(e, grid, true), tol);
      // A bare name picks its parameter from the tolerance the same way.
      for (SpecularKind kind : {SpecularKind::kCosK, SpecularKind::kSchlickK, SpecularKind::kLyon}) {
        bool meets = false;
        const int p = shade::ChooseSpecularParam(kind, float(n), tol, &meets);
        if (meets) {
          EXPECT_LE(FloatMaxError(shade::MakeSpecular(kind, p, float(n)), grid, false), tol) << int(kind);
        }
      }
    }
  });
  // A frame with several exponents: one kind, every material within the tolerance.
  std::vector<shade::SpecularEval> specs;
  const std::vector<float> exps = {8, 64, 300, 1000};
  shade::ResolveFrameSpecular("auto", 1.0f / 255, shade::DefaultSpecular::kAuto, exps, &specs);
  ASSERT_EQ(specs.size(), exps.size());
  for (size_t i = 0; i < exps.size(); ++i) {
    EXPECT_EQ(specs[i].kind, specs[0].kind);
    EXPECT_LE(FloatMaxError(specs[i], DenseGrid(exps[i]), false), 1.0 / 255);
  }
}

// Per compiled SIMD target (Highway's parametric tests: the target is set up and reset
// around each test, whatever it asserts).
class SpecularPerTarget : public hwy::TestWithParamTarget {};
HWY_TARGET_INSTANTIATE_TEST_SUITE_P(SpecularPerTarget);

TEST_P(SpecularPerTarget, SimdMatchesScalar) {
  std::vector<float> t;
  for (int i = 0; i <= 20000; ++i) t.push_back(float(std::cos(std::numbers::pi / 2 * i / 20000)));
  // Values just outside [0, 1] as rounding gives them, and exact 0 and 1.
  for (float v : {0.0f, 1.0f, 1.0000001f, -1e-7f, 0.5f}) t.push_back(v);
  std::vector<float> out(t.size());
  {
    double worst = 0;
    for (const Case& c : TableCases())
      for (double n : kTableN) {
        const SpecularEval e = shade::MakeSpecular(c.kind, c.param, float(n));
        shade::EvalSpecularSimd(e, t.data(), out.data(), t.size());
        for (size_t i = 0; i < t.size(); ++i) {
          const double d = std::abs(double(out[i]) - double(shade::EvalSpecular(e, t[i])));
          worst = std::max(worst, d);
          ASSERT_LE(d, 1e-6) << Name(c, n) << " t=" << t[i];
        }
      }
    std::printf("%s: SIMD vs scalar max difference %.3g\n", ActiveSimdTarget().c_str(), worst);
  }
}

TEST(Specular, ParsingAndDefaults) {
  EXPECT_TRUE(shade::ParseSpecular("auto").isAuto);
  EXPECT_EQ(shade::ParseSpecular("cosk:3").param, 3);
  EXPECT_EQ(shade::ParseSpecular("lyon:7").kind, SpecularKind::kLyon);
  EXPECT_EQ(shade::ParseSpecular("schlick-k").param, 0);
  for (const char* bad : {"", "pow", "cosk:5", "cosk:0", "cosk:x", "lyon:17", "schlick:2", "auto:1", "cosk:"})
    EXPECT_THROW(shade::ParseSpecular(bad), Error) << bad;
  // The default: exact pow for the exact/reference methods, auto for the others.
  std::vector<shade::SpecularEval> specs;
  using shade::DefaultSpecular;
  EXPECT_EQ(shade::ResolveFrameSpecular("", 1.0f / 255, DefaultSpecular::kExactPow, {64}, &specs), SpecularKind::kExact);
  // The references and the per-vertex and per-face models keep exact pow; the
  // accelerated Phong methods take auto.
  for (const shade::MethodInfo& m : shade::kMethods) {
    const bool keepsExact = m.model != ShadingModel::kPhong || m.id == shade::Method::kPhongExact;
    EXPECT_EQ(m.specular == DefaultSpecular::kExactPow, keepsExact) << m.name;
  }
  EXPECT_NE(shade::ResolveFrameSpecular("", 1.0f / 255, DefaultSpecular::kAuto, {64}, &specs), SpecularKind::kExact);
  EXPECT_THROW(shade::ResolveFrameSpecular("auto", 0, DefaultSpecular::kAuto, {64}, &specs), Error);
  EXPECT_THROW(shade::ResolveFrameSpecular("auto", 2, DefaultSpecular::kAuto, {64}, &specs), Error);
}

TEST(Specular, SceneFileKeys) {
  const std::string dir = std::string(FASTSHADE_TEST_DATA) + "/models";
  const Scene s = ParseScene(R"({"models": [{"file": "cube.obj"}],
                                 "shading": {"specular": "lyon:7", "specular_tolerance": 0.01}})",
                             dir, "scene.json");
  EXPECT_EQ(s.shading.specular, "lyon:7");
  EXPECT_FLOAT_EQ(s.shading.specular_tolerance, 0.01f);
  EXPECT_FLOAT_EQ(ParseScene(R"({"models": [{"file": "cube.obj"}]})", dir, "scene.json").shading.specular_tolerance,
                  1.0f / 255);
  for (const char* bad : {R"({"models": [{"file": "cube.obj"}], "shading": {"specular_tolerance": 0}})",
                          R"({"models": [{"file": "cube.obj"}], "shading": {"specular_tolerance": 1.5}})",
                          R"({"models": [{"file": "cube.obj"}], "shading": {"specular": 3}})"})
    EXPECT_THROW(ParseScene(bad, dir, "scene.json"), Error) << bad;
  // The name is checked when the scene is rendered.
  Scene bogus = s;
  bogus.shading.specular = "bogus";
  EXPECT_THROW(Render(bogus), Error);
}

// ---- whole images ----

using scenes::MaxDiff;  // MaxDiff, Psnr and StandardScenes: test_scenes.h
using scenes::Psnr;
using scenes::StandardScenes;

TEST(SpecularImages, EachEvaluatorAgainstExact) {
  const std::vector<std::string> evaluators = {"cosk:1", "cosk:3", "cosk", "schlick", "schlick-k", "poly2",
                                               "poly3",  "lyon:4", "lyon",  "auto"};
  for (auto& [name, scene] : StandardScenes()) {
    const Image exact = Render(scene, {.threads = 2});
    Scene def = scene;
    def.shading.specular = "exact";
    EXPECT_EQ(MaxDiff(Render(def, {.threads = 2}), exact), 0) << name << ": default is exact pow";
    for (const std::string& ev : evaluators) {
      Scene s = scene;
      s.shading.specular = ev;
      const Image img = Render(s, {.threads = 2});
      const int diff = MaxDiff(img, exact);
      std::printf("%-16s %-10s PSNR %7.2f dB, max diff %3d levels\n", name.c_str(), ev.c_str(), Psnr(img, exact), diff);
      if (ev == "auto") {
        EXPECT_LE(diff, 1) << name << ": auto at 1/255";
        // The scalar reference with auto within one level of the SIMD image too.
        EXPECT_LE(MaxDiff(Render(s, {.threads = 2, .scalar_reference = true}), img), 1) << name;
      }
    }
  }
}

TEST(SpecularImages, FlatAndGouraudUseAnExplicitEvaluator) {
  for (ShadingModel model : {ShadingModel::kFlat, ShadingModel::kGouraud}) {
    Scene s = scenes::SphereOnPlane(320, 240, model);
    const Image exact = Render(s, {.threads = 2});
    s.shading.specular = "cosk:1";
    EXPECT_GT(MaxDiff(Render(s, {.threads = 2}), exact), 2) << ToString(model);
    s.shading.specular = "auto";
    EXPECT_LE(MaxDiff(Render(s, {.threads = 2}), exact), 1) << ToString(model);
  }
}

TEST(SpecularCli, BrdfCsvAndOptions) {
  const std::string out = std::string(FASTSHADE_TEST_OUT) + "/brdf.csv";
  const std::string cmd = std::string(FASTSHADE_CLI) + " brdf --csv --bench-ms 0 > " + out;
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  FILE* f = std::fopen(out.c_str(), "r");
  ASSERT_TRUE(f);
  char line[512];
  ASSERT_TRUE(std::fgets(line, sizeof line, f));
  EXPECT_STREQ(line, "evaluator,param,n,max_abs_error,rms_error,integral_error,ns_per_eval\n");
  int rows = 0;
  while (std::fgets(line, sizeof line, f)) ++rows;
  std::fclose(f);
  EXPECT_EQ(rows, int(TableCases().size() * kTableN.size()));
  // Usage errors exit with status 2 and write no image.
  const std::string png = std::string(FASTSHADE_TEST_OUT) + "/specular_usage.png";
  std::filesystem::remove(png);
  for (const std::string args : {"--specular bogus", "--specular cosk:5", "--specular auto --specular-tolerance 0"}) {
    const std::string run = std::string(FASTSHADE_CLI) + " render " + args + " -o " + png + " 2>/dev/null";
    EXPECT_EQ(WEXITSTATUS(std::system(run.c_str())), 2) << args;
  }
  EXPECT_FALSE(std::filesystem::exists(png));
  // A good choice renders.
  const std::string ok = std::string(FASTSHADE_CLI) + " render --size 160x90 --specular lyon:6 -o " + png;
  EXPECT_EQ(std::system(ok.c_str()), 0);
}

}  // namespace
}  // namespace fastshade
