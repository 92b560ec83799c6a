// METHODS.md §4 and §9 (docs/HIGHLIGHTS.md): the highlight analysis, the Gouraud method
// "highlight" (watertight splitting, the peak it keeps, the error it cuts) and adaptive
// shading (at most one level from the same method without it).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <set>
#include <sstream>

#include "fastshade/fastshade.h"
#include "highlight_scenes.h"
#include "hwy/targets.h"
#include "hwy/tests/hwy_gtest.h"
#include "raster/setup.h"
#include "render/frame.h"
#include "render/renderer.h"
#include "shade/highlight_split.h"
#include "shade/highlight.h"
#include "shade/specular.h"

namespace fastshade {
namespace {

using shade::Dir3;

Dir3 Unit(Dir3 v) { return shade::ScaleD(v, 1.0 / shade::NormD(v)); }

Dir3 RandomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  return Unit({g(rng), g(rng), g(rng)});
}

// A unit vector within `angle` radians of `axis`.
Dir3 Near(std::mt19937_64& rng, Dir3 axis, double angle) {
  std::uniform_real_distribution<double> u(0, 1);
  return Unit(shade::AddD(axis, shade::ScaleD(RandomUnit(rng), std::tan(angle) * std::sqrt(u(rng)))));
}

double NdotH(Dir3 n, Dir3 h) { return shade::DotD(n, h) / shade::NormD(n); }

// ---- the analysis (shade/highlight.h) ----

TEST(HighlightAnalysis, EdgePeakIsTheMaximumAlongTheEdge) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> len(0.3, 3.0);
  int interior = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const Dir3 H = RandomUnit(rng);
    const Dir3 a = Near(rng, H, 0.8), b = Near(rng, a, 0.7);
    const Dir3 U = shade::ScaleD(a, len(rng)), V = shade::ScaleD(b, len(rng));  // lengths differ
    const shade::EdgePeak p = shade::MaxAlongEdge(U, V, H);
    double best = -2;
    for (int i = 0; i <= 20000; ++i) best = std::max(best, NdotH(shade::Lerp(U, V, i / 20000.0), H));
    ASSERT_GE(p.value, best - 1e-12) << trial;
    ASSERT_LE(p.value, best + 1e-6) << trial;  // the sampling's resolution
    // The value is the one at u.
    ASSERT_NEAR(NdotH(shade::Lerp(U, V, p.u), H), p.value, 1e-12) << trial;
    if (p.interior) {
      ++interior;
      // §4's formula in the unit vectors' parameter gives the same point.
      const double c = shade::DotD(a, b), aa = shade::DotD(a, H), bb = shade::DotD(b, H);
      const double t = (bb - aa * c) / ((1 - c) * (aa + bb));
      ASSERT_NEAR(NdotH(shade::Lerp(a, b, t), H), p.value, 1e-12) << trial;
    }
  }
  EXPECT_GT(interior, 300);
}

TEST(HighlightAnalysis, InteriorPeakIsWhereTheNormalIsH) {
  std::mt19937_64 rng(2);
  int inside = 0, outside = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const Dir3 H = RandomUnit(rng);
    const Dir3 U[3] = {shade::ScaleD(Near(rng, H, 0.5), 2.0), Near(rng, H, 0.5), shade::ScaleD(Near(rng, H, 0.5), 0.5)};
    double beta[3];
    if (shade::InteriorPeak(U, H, beta)) {
      ++inside;
      Dir3 n;
      for (int i = 0; i < 3; ++i) {
        ASSERT_GE(beta[i], 0.0);
        n = shade::AddD(n, shade::ScaleD(U[i], beta[i]));
      }
      ASSERT_NEAR(beta[0] + beta[1] + beta[2], 1.0, 1e-12);
      ASSERT_NEAR(NdotH(n, H), 1.0, 1e-12);
    } else {
      ++outside;
      // Then no point of a barycentric grid has its normal at H.
      double best = -2;
      for (int i = 0; i <= 60; ++i)
        for (int j = 0; i + j <= 60; ++j) {
          const double b0 = i / 60.0, b1 = j / 60.0, b2 = 1 - b0 - b1;
          best = std::max(best, NdotH(shade::AddD(shade::AddD(shade::ScaleD(U[0], b0), shade::ScaleD(U[1], b1)),
                                                  shade::ScaleD(U[2], b2)), H));
        }
      ASSERT_LT(best, 1.0 - 1e-9) << trial;
    }
  }
  EXPECT_GT(inside, 300);
  EXPECT_GT(outside, 300);
}

// The exact maximum of max(0, N̂·H) over the triangle by dense sampling (an underestimate
// by at most the sampling's resolution).
double SampledMax(const Dir3 U[3], Dir3 H) {
  double best = 0;
  const int n = 120;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; i + j <= n; ++j) {
      const double b0 = double(i) / n, b1 = double(j) / n, b2 = 1 - b0 - b1;
      best = std::max(best, NdotH(shade::AddD(shade::AddD(shade::ScaleD(U[0], b0), shade::ScaleD(U[1], b1)),
                                              shade::ScaleD(U[2], b2)), H));
    }
  for (int e = 0; e < 3; ++e) best = std::max(best, shade::MaxAlongEdge(U[e], U[(e + 1) % 3], H).value);
  return best;
}

TEST(HighlightAnalysis, HighlightPossibleIsConservativeAndTight) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> cutoffs(0.5, 1.0);
  int no = 0, yes = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const Dir3 H = RandomUnit(rng);
    const double spread = trial % 4 == 0 ? 0.02 : 0.4;  // smooth-mesh triangles and coarse ones
    const Dir3 c = Near(rng, H, 0.9);
    const Dir3 U[3] = {Near(rng, c, spread), Near(rng, c, spread), Near(rng, c, spread)};
    const double cut = cutoffs(rng);
    const double sampled = SampledMax(U, H);
    if (!shade::HighlightPossible(U, H, cut)) {
      ++no;
      ASSERT_LT(sampled, cut) << trial;  // conservative
    } else {
      ++yes;
      // ...and not more than its margin and the sampling's resolution beyond the truth.
      ASSERT_GE(sampled, cut - shade::kHighlightBoundMargin - 2e-4) << trial;
    }
  }
  EXPECT_GT(no, 500);
  EXPECT_GT(yes, 500);
  // Identical normals (a flat region): the vertices decide, nothing is inside.
  const Dir3 n = Unit({0.1, 0.2, 1.0}), H = Unit({0, 0, 1});
  const Dir3 flat[3] = {n, n, n};
  EXPECT_FALSE(shade::HighlightPossible(flat, H, NdotH(n, H) + 1e-3));
  EXPECT_TRUE(shade::HighlightPossible(flat, H, NdotH(n, H)));
}

TEST(HighlightAnalysis, CutoffsBoundTheSkippedTerm) {
  const std::vector<shade::FrameLight> lights = {{{0, 0, 1}, {0, 0, 1}, {1, 1, 1}}, {{0, 1, 0}, {0, 1, 0}, {0.3f, 0.3f, 0.4f}}};
  int checked = 0;
  for (const char* ev : {"exact", "schlick", "lyon", "poly2", "cosk:3", "auto"})
    for (float n : {0.0f, 1.0f, 8.0f, 64.0f, 100.0f, 512.0f, 1000.0f}) {
      std::vector<shade::FrameMaterial> materials(2);
      materials[0].ks = {0.6f, 0.5f, 0.4f}, materials[0].shininess = n;
      materials[1].ks = {0, 0, 0}, materials[1].shininess = n;  // never visible
      shade::ResolveSpecular(ev, 1.0f / 255.0f, shade::DefaultSpecular::kExactPow, &materials);
      const std::vector<float> cut = shade::AdaptiveCutoffs(materials, lights);
      ASSERT_EQ(cut.size(), 4u);
      EXPECT_GT(cut[2], 1.0f) << ev << " n " << n;
      EXPECT_GT(cut[3], 1.0f);
      for (int l = 0; l < 2; ++l) {
        const Vec3 col = lights[l].color;
        const double k = 255.0 * std::max({col.x * 0.6, col.y * 0.5, col.z * 0.4});
        const double budget = shade::kAdaptiveBudgetLevels / 2;
        const float c = cut[l];
        if (n == 0.0f) {
          EXPECT_LE(c, 0.0f) << ev;  // t^0 = 1 is visible everywhere (schlick's 0/0 at t = 0 aside)
        }
        for (int i = 0; i <= 100000; ++i) {
          const float t = float(i) / 100000.0f;
          if (!(t < c)) break;
          ASSERT_LE(k * shade::SpecularTerm(materials[0], t), budget) << ev << " n " << n << " t " << t;
          ++checked;
        }
        if (c >= 0.0f && c <= 1.0f) {  // tight: just above, the term is over the budget
          EXPECT_GT(k * shade::SpecularTerm(materials[0], std::nextafter(c, 2.0f)), budget) << ev << " n " << n;
        }
      }
    }
  EXPECT_GT(checked, 100000);
}

// ---- whole images ----

int MaxDiff(const Image& a, const Image& b) {
  int m = 0;
  for (size_t i = 0; i < a.rgb.size(); ++i) m = std::max(m, std::abs(int(a.rgb[i]) - int(b.rgb[i])));
  return m;
}

// Every standard scene, every model and method, the scene's own exponents and 8, 64, 512.
TEST(Adaptive, WithinOneLevelOfTheSameMethodOnEveryStandardScene) {
  for (const auto& [name, base] : scenes::AdaptiveStandardScenes()) {
    for (ShadingModel model : {ShadingModel::kFlat, ShadingModel::kGouraud, ShadingModel::kPhong})
      for (const std::string& method : SupportedMethods(model))
        for (float n : {0.0f, 8.0f, 64.0f, 512.0f}) {  // 0: the scene's own
          Scene s = base;
          s.shading.model = model;
          s.shading.method = method;
          if (n > 0)
            for (Model& m : s.models) m.material.shininess = n;
          RenderStats full, fast;
          const Image a = Render(s, {.threads = 2}, &full);
          s.shading.adaptive = true;
          const Image b = Render(s, {.threads = 2}, &fast);
          const int diff = MaxDiff(a, b);
          std::printf("%-26s %-7s %-18s n=%-4g max diff %d, full model %llu of %llu\n", name.c_str(), ToString(model),
                      method.c_str(), n, diff, (unsigned long long)fast.triangles_full_model,
                      (unsigned long long)fast.triangles_setup);
          EXPECT_LE(diff, 1) << name << " " << ToString(model) << " " << method << " n=" << n;
          EXPECT_EQ(full.pixels_shaded, fast.pixels_shaded);
          EXPECT_LE(fast.triangles_full_model, fast.triangles_setup);
          // It does leave out work: at n = 512 most triangles have no highlight.
          if (n == 512.0f && method != "highlight") {
            EXPECT_LT(fast.triangles_full_model * 2, fast.triangles_setup) << name << " " << ToString(model);
          }
        }
  }
}

TEST(Adaptive, PhongLeavesOutSpecularPerTriangle) {
  // A sphere lit from the camera at n = 512: most triangles have no highlight, and the
  // adaptive image differs from the full one (the left-out terms are not all zero).
  Scene s = scenes::SphereOnPlane(320, 240, ShadingModel::kPhong);
  for (Model& m : s.models) m.material.shininess = 512;
  const Image a = Render(s, {.threads = 2});
  s.shading.adaptive = true;
  RenderStats st;
  const Image b = Render(s, {.threads = 2}, &st);
  EXPECT_LE(MaxDiff(a, b), 1);
  EXPECT_GT(st.triangles_full_model, 0u);
  EXPECT_LT(st.triangles_full_model * 5, st.triangles_setup);
  // The scalar reference honours the flag as the SIMD shader does.
  EXPECT_LE(MaxDiff(Render(s, {.threads = 2, .scalar_reference = true}), b), 1);
}

using scenes::ErrorIn;
using scenes::HighlightRegion;
using scenes::RegionError;

struct QualityCase {
  const char* name;
  Scene scene;
  int classicMissesBy;  // the peak classic Gouraud loses, at least (levels); -1: no claim
  int peakWithin;       // |peak(highlight) − peak(phong)|, at most (levels)
  double factor;        // RMS error in the region cut by at least this factor
};

TEST(HighlightMethod, KeepsThePeakAndCutsTheErrorAgainstPhong) {
  // Measured (docs/HIGHLIGHTS.md): classic misses the peaks by 71 and 44 levels, highlight
  // hits them exactly; the RMS error falls 21.8x, 15.0x and 10.5x.
  std::vector<QualityCase> cases = {{"icosphere 80", scenes::IcosphereScene(1), 60, 2, 15.0},
                                    {"icosphere 320", scenes::IcosphereScene(2), 35, 2, 10.0}};
  if (std::filesystem::exists(scenes::BunnyPath())) cases.push_back({"bunny", scenes::BunnyScene(), -1, 2, 7.0});
  for (QualityCase& q : cases) {
    Scene s = q.scene;
    const std::vector<bool> region = HighlightRegion(s);
    s.shading.model = ShadingModel::kPhong, s.shading.method = "exact";
    const Image phong = Render(s, {.threads = 2});
    s.shading.model = ShadingModel::kGouraud, s.shading.method = "reference";
    RenderStats classicStats, hlStats;
    const Image classic = Render(s, {.threads = 2}, &classicStats);
    s.shading.method = "highlight";
    const Image hl = Render(s, {.threads = 2}, &hlStats);
    const RegionError p = ErrorIn(phong, phong, region), c = ErrorIn(classic, phong, region), h = ErrorIn(hl, phong, region);
    std::printf("%-14s region %d px, peak phong %d classic %d highlight %d; RMS %.2f -> %.2f (x%.1f), max %d -> %d; "
                "%llu triangles split into %llu pieces\n",
                q.name, p.pixels, p.peak, c.peak, h.peak, c.rms, h.rms, c.rms / h.rms, c.maxError, h.maxError,
                (unsigned long long)hlStats.triangles_split, (unsigned long long)hlStats.highlight_pieces);
    EXPECT_GT(p.pixels, 200) << q.name;
    // (The bunny's brightest highlight falls on a vertex, where classic Gouraud has it too.)
    if (q.classicMissesBy >= 0) {
      EXPECT_GE(p.peak - c.peak, q.classicMissesBy) << q.name << ": classic Gouraud misses the peak";
    }
    EXPECT_LT(h.maxError * 3, c.maxError * 2) << q.name;
    EXPECT_LE(std::abs(p.peak - h.peak), q.peakWithin) << q.name;
    EXPECT_GE(c.rms / h.rms, q.factor) << q.name;
    EXPECT_GT(hlStats.triangles_split, 0u);
    // The same pixels drawn, at the same depth: splitting changes colours only.
    EXPECT_EQ(hlStats.pixels_shaded, classicStats.pixels_shaded) << q.name;
    const uint32_t bg = shade::PackColor(s.background);
    for (size_t i = 0; i < region.size(); ++i) {
      const bool a = classic.rgb[i * 3] == uint8_t(bg) && classic.rgb[i * 3 + 1] == uint8_t(bg >> 8) &&
                     classic.rgb[i * 3 + 2] == uint8_t(bg >> 16);
      const bool b = hl.rgb[i * 3] == uint8_t(bg) && hl.rgb[i * 3 + 1] == uint8_t(bg >> 8) && hl.rgb[i * 3 + 2] == uint8_t(bg >> 16);
      ASSERT_EQ(a, b) << q.name << " pixel " << i;
    }
  }
}

// The highlight method's scenes: an icosphere (triangles split at their highlights) and
// a sphere on a plane, two-sided and with perspective, each with and without adaptive.
std::vector<Scene> HighlightScenes() {
  std::vector<Scene> scenes = {scenes::IcosphereScene(1, 203, 151), scenes::SphereOnPlane(203, 151, ShadingModel::kGouraud)};
  scenes.push_back(scenes[1]);
  scenes.back().two_sided = true, scenes.back().cull = CullMode::kNone;
  scenes.push_back(scenes[0]);
  scenes.back().shading.perspective_correct = true;
  std::vector<Scene> all;
  for (Scene& s : scenes) {
    s.shading.method = "highlight";
    for (bool adaptive : {false, true}) {
      s.shading.adaptive = adaptive;
      all.push_back(s);
    }
  }
  return all;
}

TEST(HighlightMethod, SameBytesAtAnyThreadCountAndAsTheScalarReference) {
  for (const Scene& s : HighlightScenes()) {
    const Image one = Render(s, {.threads = 1});
    for (int threads : {2, 3, 8}) EXPECT_EQ(Render(s, {.threads = threads}).rgb, one.rgb) << threads << " threads";
    EXPECT_EQ(Render(s, {.threads = 2, .scalar_reference = true}).rgb, one.rgb);
  }
}

// Per compiled SIMD target (Highway's parametric tests: the target is set up and reset
// around each test, whatever it asserts).
class HighlightPerTarget : public hwy::TestWithParamTarget {};
HWY_TARGET_INSTANTIATE_TEST_SUITE_P(HighlightPerTarget);

TEST_P(HighlightPerTarget, WritesTheScalarReferencesBytes) {
  for (const Scene& s : HighlightScenes())
    EXPECT_EQ(Render(s, {.threads = 2}).rgb, Render(s, {.threads = 2, .scalar_reference = true}).rgb);
}

TEST(HighlightMethod, UnsplitTrianglesAreClassicGouraud) {
  // Without a specular term nothing is split and the image is exactly `reference`.
  Scene s = scenes::IcosphereScene(2);
  for (Model& m : s.models) m.material.specular = {0, 0, 0};
  s.shading.method = "reference";
  const Image classic = Render(s, {.threads = 2});
  s.shading.method = "highlight";
  RenderStats st;
  EXPECT_EQ(Render(s, {.threads = 2}, &st).rgb, classic.rgb);
  EXPECT_EQ(st.triangles_split, 0u);
}

// ---- watertightness: screen triangles with normals, counted by the tile workers ----

// A jittered grid of screen triangles over [-2, w+2] x [-2, h+2] whose vertex normals are
// those of a sphere bulging towards the viewer, so that the highlights of the two lights
// fall inside triangles and across their edges.
struct NormalGrid {
  std::vector<raster::ScreenVertex> verts;
  std::vector<Vec3> normals;
};

NormalGrid MakeNormalGrid(int cols, int rows, int w, int h, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> jitter(-0.22f, 0.22f);
  const float x0 = -2, y0 = -2, cw = (w + 4.0f) / cols, ch = (h + 4.0f) / rows;
  std::vector<raster::ScreenVertex> pts;
  std::vector<Vec3> nrm;
  for (int j = 0; j <= rows; ++j)
    for (int i = 0; i <= cols; ++i) {
      const bool border = i == 0 || j == 0 || i == cols || j == rows;
      raster::ScreenVertex v{};
      v.x = x0 + i * cw + (border ? 0 : jitter(rng) * cw);
      v.y = y0 + j * ch + (border ? 0 : jitter(rng) * ch);
      v.z = 0.5f, v.invW = 1;
      const float nx = (v.x - w * 0.5f) / (0.7f * w), ny = (v.y - h * 0.5f) / (0.7f * w);
      nrm.push_back(Normalize(Vec3{nx, -ny, std::sqrt(std::max(0.05f, 1 - nx * nx - ny * ny))}));
      v.attr[0] = v.attr[1] = v.attr[2] = 0.5f;
      pts.push_back(v);
    }
  NormalGrid g;
  auto add = [&](int a, int b, int c) {
    for (int k : {a, b, c}) g.verts.push_back(pts[k]), g.normals.push_back(nrm[k]);
  };
  auto P = [&](int i, int j) { return j * (cols + 1) + i; };
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i) {
      if ((i + j) % 2) add(P(i, j), P(i + 1, j), P(i + 1, j + 1)), add(P(i, j), P(i + 1, j + 1), P(i, j + 1));
      else add(P(i, j), P(i + 1, j), P(i, j + 1)), add(P(i + 1, j), P(i + 1, j + 1), P(i, j + 1));
    }
  return g;
}

shade::FrameShading GridShading(float shininess) {
  shade::FrameShading s;
  s.method = shade::Method::kHighlight;
  shade::FrameMaterial m{{0.05f, 0.05f, 0.05f}, {0.5f, 0.3f, 0.2f}, {0.7f, 0.7f, 0.7f}, shininess};
  s.materials = {m};
  const Vec3 V{0, 0, 1};
  for (Vec3 h : {Vec3{-0.3f, 0.25f, 1}, Vec3{0.35f, -0.1f, 1}}) {
    const Vec3 H = Normalize(h);
    s.lights.push_back({Normalize(scenes::LightForHalfVector(H, V)), H, {0.8f, 0.8f, 0.8f}});
  }
  return s;
}

// The grid's triangles through the highlight split, binning and the SIMD tile workers in
// coverage mode: how many pieces cover each pixel.
std::vector<uint32_t> HighlightCoverageCounts(const NormalGrid& g, const shade::FrameShading& shading, int width,
                                              int height, shade::HighlightCounters* counters) {
  raster::SetupOptions options;
  options.numPlanes = 3;
  std::vector<raster::BinnedChunk> chunks(1);
  for (size_t t = 0; t + 2 < g.verts.size(); t += 3)
    shade::EmitHighlightTriangle(&g.verts[t], &g.normals[t], width, height, options, 0, shading, &chunks[0].tris,
                                 counters);
  raster::BinTriangles(raster::TileGrid::ForImage(width, height), &chunks[0]);
  return render::CoverageCounts(chunks, width, height);
}

TEST(HighlightMethod, PiecesCoverEveryPixelExactlyOnce) {
  const int w = 257, h = 193;
  uint32_t seed = 1;
  for (int cells : {2, 5, 12, 40}) {
    for (float n : {16.0f, 128.0f, 1000.0f}) {
      SCOPED_TRACE(::testing::Message() << cells << " cells, n " << n);
      const NormalGrid g = MakeNormalGrid(cells, cells, w, h, seed++);
      shade::HighlightCounters counters;
      const std::vector<uint32_t> counts = HighlightCoverageCounts(g, GridShading(n), w, h, &counters);
      int bad = 0;
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const uint32_t c = counts[size_t(y) * w + x];
          if (c != 1 && bad++ < 10) ADD_FAILURE() << "pixel (" << x << ", " << y << ") covered " << c << " times";
        }
      EXPECT_EQ(bad, 0);
      EXPECT_GT(counters.split, 0u);
      if (cells <= 12) {
        EXPECT_GT(counters.pieces, 4 * counters.split) << "recursion splits the pieces again";
      }
    }
  }
}

TEST(HighlightMethod, SharedEdgesAreSplitTheSameFromBothSides) {
  const int w = 257, h = 193;
  const NormalGrid g = MakeNormalGrid(6, 5, w, h, 7);
  const shade::FrameShading shading = GridShading(128);
  using Point = std::array<int64_t, 2>;
  std::vector<std::vector<shade::PieceVertices>> pieces(g.verts.size() / 3);
  for (size_t t = 0; t < pieces.size(); ++t) shade::HighlightPieces(&g.verts[t * 3], &g.normals[t * 3], shading, w, h, &pieces[t]);
  auto snapped = [](const raster::ScreenVertex& v) {
    return Point{std::lrint(double(v.x) * 256), std::lrint(double(v.y) * 256)};
  };
  // The piece vertices strictly inside segment ab, within 4/256 pixel of it (split points
  // are snapped off the line by at most 1/512 pixel per level).
  auto onSegment = [](const std::vector<shade::PieceVertices>& ps, Point a, Point b) {
    std::set<Point> out;
    const double dx = double(b[0] - a[0]), dy = double(b[1] - a[1]), len = std::hypot(dx, dy);
    for (const shade::PieceVertices& p : ps)
      for (const auto& v : p) {
        const double rx = double(v[0] - a[0]), ry = double(v[1] - a[1]);
        const double along = (rx * dx + ry * dy) / len, across = std::abs(rx * dy - ry * dx) / len;
        if (across <= 4 && along > 1 && along < len - 1) out.insert(v);
      }
    return out;
  };
  int sharedEdges = 0, splitEdges = 0;
  for (size_t t = 0; t < pieces.size(); ++t)
    for (size_t u = t + 1; u < pieces.size(); ++u)
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          const Point a = snapped(g.verts[t * 3 + i]), b = snapped(g.verts[t * 3 + (i + 1) % 3]);
          const Point c = snapped(g.verts[u * 3 + j]), d = snapped(g.verts[u * 3 + (j + 1) % 3]);
          if (!((a == c && b == d) || (a == d && b == c))) continue;
          ++sharedEdges;
          const std::set<Point> s1 = onSegment(pieces[t], a, b), s2 = onSegment(pieces[u], a, b);
          EXPECT_EQ(s1, s2) << "triangles " << t << " and " << u;
          splitEdges += !s1.empty();
        }
  EXPECT_GT(sharedEdges, 50);
  EXPECT_GT(splitEdges, 3);
}

// ---- the options ----

TEST(HighlightOptions, SceneFileKeyAndCli) {
  const std::string dir = std::string(FASTSHADE_TEST_DATA) + "/models";
  EXPECT_TRUE(ParseScene(R"({"models": [{"file": "cube.obj"}], "shading": {"adaptive": true}})", dir, "s.json")
                  .shading.adaptive);
  EXPECT_FALSE(ParseScene(R"({"models": [{"file": "cube.obj"}]})", dir, "s.json").shading.adaptive);
  EXPECT_THROW(ParseScene(R"({"models": [{"file": "cube.obj"}], "shading": {"adaptive": 1}})", dir, "s.json"), Error);
  EXPECT_EQ(ParseScene(R"({"models": [{"file": "cube.obj"}], "shading": {"model": "gouraud", "method": "highlight"}})",
                       dir, "s.json")
                .shading.method,
            "highlight");

  const std::string out = std::string(FASTSHADE_TEST_OUT) + "/highlight_cli";
  const std::string cmd = std::string(FASTSHADE_CLI) + " render --shading gouraud --method highlight --adaptive --timings" +
                          " --size 320x240 -o " + out + ".png 2> " + out + ".txt";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream f(out + ".txt");
  std::stringstream text;
  text << f.rdbuf();
  EXPECT_NE(text.str().find("took the full model"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("triangles split into"), std::string::npos) << text.str();
  const std::vector<std::string> methods = SupportedMethods(ShadingModel::kGouraud);
  EXPECT_NE(std::find(methods.begin(), methods.end(), "highlight"), methods.end());
}

}  // namespace
}  // namespace fastshade
