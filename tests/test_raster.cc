// Rasterization: exact span stepping and watertight coverage, counted through the frame's
// own setup, binning and tile workers (render::CoverageCounts).
#include <gtest/gtest.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

#include "raster/setup.h"
#include "raster/span_walker.h"
#include "render/renderer.h"
#include "screen_meshes.h"

namespace fastshade {
namespace {

using raster::ScreenVertex;

ScreenVertex V(float x, float y) {
  ScreenVertex v{};
  v.x = x;
  v.y = y;
  v.z = 0.5f;
  v.invW = 1.0f;
  return v;
}

void AddTri(std::vector<ScreenVertex>* out, ScreenVertex a, ScreenVertex b, ScreenVertex c) {
  out->push_back(a);
  out->push_back(b);
  out->push_back(c);
}

std::vector<ScreenVertex> JitteredGrid(int cols, int rows, float x0, float y0, float x1, float y1, float jitter,
                                       uint32_t seed) {
  return scenes::JitteredGrid(cols, rows, x0, y0, x1, y1, jitter, seed,
                              [](double x, double y, std::mt19937&) { return V(float(x), float(y)); });
}

// Expects every pixel of the image to be covered exactly once; reports the first few
// offenders.
void ExpectCoveredOnce(const std::vector<ScreenVertex>& tris, int w, int h, int threads = 0) {
  const std::vector<uint32_t> counts = render::CoverageCounts(tris, w, h, threads);
  int bad = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const uint32_t c = counts[size_t(y) * w + x];
      if (c != 1 && bad++ < 10) ADD_FAILURE() << "pixel (" << x << ", " << y << ") covered " << c << " times";
    }
  EXPECT_EQ(bad, 0) << "pixels not covered exactly once";
}

TEST(FloorStepper, MatchesDivisionEveryRow) {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int64_t> m(-(int64_t(1) << 40), int64_t(1) << 40);
  std::uniform_int_distribution<int64_t> d(1, int64_t(1) << 30);
  for (int trial = 0; trial < 2000; ++trial) {
    int64_t value = m(rng);
    const int64_t div = d(rng), delta = m(rng) >> (trial % 20);
    raster::FloorStepper s(value, div, delta);
    for (int row = 0; row < 50; ++row) {
      const int64_t expect = value / div - ((value % div != 0) && (value < 0) ? 1 : 0);
      ASSERT_EQ(s.value(), expect) << "trial " << trial << " row " << row;
      s.Step();
      value += delta;
    }
  }
}

// The two row steps of RowSpans give the same run on every row, and the run is exactly the
// pixels the inside test (raster::Covers) accepts, for random triangles of every size
// and both windings, inside windows that cut them anywhere.
TEST(RowSpans, BothRowStepsGiveTheInsideTestsRuns) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<float> pos(-40.0f, 240.0f), size(0.2f, 120.0f), u(0.0f, 1.0f);
  int rows = 0;
  for (int n = 0; n < 3000; ++n) {
    const float x = pos(rng), y = pos(rng), s = size(rng);
    float px[3] = {x, x + s * u(rng), x + s * (u(rng) - 0.5f)}, py[3] = {y, y + s * (u(rng) - 0.5f), y + s * u(rng)};
    // Horizontal edges (the flat kind) and vertices on pixel centres (ties) in a third each.
    const float kind = u(rng);
    if (kind < 0.33f) py[1] = py[0];
    if (kind > 0.66f || kind < 0.15f)
      for (int i = 0; i < 3; ++i) px[i] = std::floor(px[i]) + 0.5f, py[i] = std::floor(py[i]) + 0.5f;
    const ScreenVertex v[3] = {V(px[0], py[0]), V(px[1], py[1]), V(px[2], py[2])};
    raster::TriangleSetup tri;
    if (raster::SetupTriangle(v, 200, 200, raster::SetupOptions{}, &tri) != raster::SetupResult::kOk) continue;
    const int x0 = tri.minX + int(u(rng) * 3), y0 = tri.minY, width = std::max(1, tri.maxX - x0);
    raster::RowSpans<raster::RowStep::kBranchFree> branchFree(tri.edges, x0, y0, width);
    raster::RowSpans<raster::RowStep::kByKind> byKind(tri.edges, x0, y0, width);
    for (int row = y0; row < tri.maxY; ++row, ++rows) {
      int lo1, hi1, lo2, hi2;
      branchFree.Next(&lo1, &hi1);
      byKind.Next(&lo2, &hi2);
      if (lo1 >= hi1) lo1 = hi1 = 0;  // empty runs may say so differently
      if (lo2 >= hi2) lo2 = hi2 = 0;
      ASSERT_EQ(lo1, lo2) << "triangle " << n << " row " << row;
      ASSERT_EQ(hi1, hi2) << "triangle " << n << " row " << row;
      for (int col = x0; col < x0 + width; ++col)
        ASSERT_EQ(raster::Covers(tri.edges, col, row), col >= lo1 && col < hi1)
            << "triangle " << n << " pixel " << col << "," << row;
    }
  }
  EXPECT_GT(rows, 10000);
}

TEST(Watertight, JitteredGridsCoverEveryPixelOnce) {
  // Grids larger than the image (the border is outside) at several densities, including
  // cells smaller than a pixel.
  const int w = 257, h = 193;
  int seed = 1;
  for (int cells : {3, 17, 64, 300}) {
    SCOPED_TRACE(cells);
    ExpectCoveredOnce(JitteredGrid(cells, cells, -3.3f, -2.7f, w + 4.1f, h + 3.9f, 0.24f, seed++), w, h);
  }
}

TEST(Watertight, PixelCentreAlignedGridUsesTopLeftRule) {
  // Every vertex on a pixel centre: many centres lie exactly on shared edges, including
  // horizontal and vertical ones, and the fill rule alone decides who draws them.
  const int w = 128, h = 96;
  ExpectCoveredOnce(JitteredGrid(16, 12, -0.5f - 8, -0.5f - 8, w - 0.5f + 8, h - 0.5f + 8, 0.0f, 1), w, h);
  // The same with axis-aligned cells of one and two pixels.
  ExpectCoveredOnce(JitteredGrid(w + 2, h + 2, -1.5f, -1.5f, w + 0.5f, h + 0.5f, 0.0f, 1), w, h);
}

TEST(Watertight, FanAroundSharedVertex) {
  const int w = 200, h = 150;
  for (const auto centre : {V(100.5f, 75.5f), V(37.25f, 91.125f), V(0.5f, 0.5f)}) {
    std::vector<ScreenVertex> tris;
    const int n = 97;  // odd: spokes at every angle, some exactly through pixel centres
    // Outer polygon: a big circle around the image, so the fan covers everything.
    std::vector<ScreenVertex> ring;
    for (int i = 0; i < n; ++i) {
      const double a = 2 * std::numbers::pi * i / n;
      ring.push_back(V(float(100 + 400 * std::cos(a)), float(75 + 400 * std::sin(a))));
    }
    for (int i = 0; i < n; ++i) AddTri(&tris, centre, ring[i], ring[(i + 1) % n]);
    ExpectCoveredOnce(tris, w, h);
  }
}

TEST(Watertight, ThinSlivers) {
  // One row of 1000 slivers per band: points along the top and bottom edge of each band,
  // offset so every triangle is a needle a fraction of a pixel wide.
  const int w = 160, h = 120;
  std::vector<ScreenVertex> tris;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const int bands = 7, n = 1000;
  // Band boundaries shared between neighbouring bands.
  std::vector<float> ys{-2.0f};
  for (int b = 1; b < bands; ++b) ys.push_back(float(b) * h / bands + 0.37f * u(rng));
  ys.push_back(h + 2.0f);
  for (int b = 0; b < bands; ++b) {
    std::vector<float> top, bottom;
    for (int i = 0; i <= n; ++i) {
      top.push_back(-2.0f + (w + 4.0f) * i / n);
      bottom.push_back(-2.0f + (w + 4.0f) * (i + 0.5f * (i > 0 && i < n)) / n);
    }
    for (int i = 0; i < n; ++i) {
      AddTri(&tris, V(top[i], ys[b]), V(top[i + 1], ys[b]), V(bottom[i], ys[b + 1]));
      AddTri(&tris, V(top[i + 1], ys[b]), V(bottom[i + 1], ys[b + 1]), V(bottom[i], ys[b + 1]));
    }
  }
  ExpectCoveredOnce(tris, w, h);
}

TEST(Watertight, SubPixelTrianglesAndThreads) {
  const int w = 96, h = 80;
  const auto tris = JitteredGrid(400, 330, -1.0f, -1.0f, w + 1.0f, h + 1.0f, 0.24f, 11);
  ExpectCoveredOnce(tris, w, h, 1);
  EXPECT_EQ(render::CoverageCounts(tris, w, h, 1), render::CoverageCounts(tris, w, h, 2));
}

// SetupTriangle drops a small triangle (box of at most 2x2 pixel centres) that covers no
// centre, and only such a one. Checked against an independent test: the signs of the
// three edge cross products at each centre, on the snapped integer coordinates, either
// winding; triangles with a centre exactly on an edge (where the fill rule decides) are
// left to the watertightness tests above.
TEST(Raster, SmallTrianglesThatCoverNoCentreAreDropped) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> corner(1.0f, 60.0f), step(-2.5f, 2.5f);
  int dropped = 0, kept = 0;
  for (int n = 0; n < 200000; ++n) {
    const float x = corner(rng), y = corner(rng);
    const ScreenVertex v[3] = {V(x, y), V(x + step(rng), y + step(rng)), V(x + step(rng), y + step(rng))};
    int64_t X[3], Y[3];
    for (int i = 0; i < 3; ++i) {
      X[i] = std::lrint(double(v[i].x) * raster::kSubpixel);
      Y[i] = std::lrint(double(v[i].y) * raster::kSubpixel);
    }
    raster::TriangleSetup tri;
    const raster::SetupResult result = raster::SetupTriangle(v, 64, 64, raster::SetupOptions{}, &tri);
    if (result == raster::SetupResult::kDegenerate) continue;
    int inside = 0;
    bool onEdge = false;
    int64_t lo[2] = {INT64_MAX, INT64_MAX}, hi[2] = {INT64_MIN, INT64_MIN};
    for (int i = 0; i < 3; ++i) {
      lo[0] = std::min(lo[0], X[i]), hi[0] = std::max(hi[0], X[i]);
      lo[1] = std::min(lo[1], Y[i]), hi[1] = std::max(hi[1], Y[i]);
    }
    // The centres inside the snapped box, each tested.
    int centresX = 0, centresY = 0;
    for (int64_t p = 0; p < 64; ++p) {
      const int64_t c = p * raster::kSubpixel + raster::kSubpixel / 2;
      centresX += c >= lo[0] && c <= hi[0];
      centresY += c >= lo[1] && c <= hi[1];
    }
    for (int64_t py = 0; py < 64; ++py) {
      const int64_t cy = py * raster::kSubpixel + raster::kSubpixel / 2;
      for (int64_t px = 0; px < 64; ++px) {
        const int64_t cx = px * raster::kSubpixel + raster::kSubpixel / 2;
        if (cx < lo[0] || cx > hi[0] || cy < lo[1] || cy > hi[1]) continue;
        int positive = 0, negative = 0;
        for (int i = 0; i < 3; ++i) {
          const int a = i, b = (i + 1) % 3;
          const int64_t cross = (X[b] - X[a]) * (cy - Y[a]) - (Y[b] - Y[a]) * (cx - X[a]);
          positive += cross > 0, negative += cross < 0;
          onEdge |= cross == 0;
        }
        inside += positive == 3 || negative == 3;
      }
    }
    if (onEdge || centresX == 0 || centresY == 0 || centresX > 2 || centresY > 2) continue;
    if (inside == 0) {
      EXPECT_EQ(result, raster::SetupResult::kNoPixels) << "triangle " << n;
      ++dropped;
    } else {
      EXPECT_EQ(result, raster::SetupResult::kOk) << "triangle " << n;
      ++kept;
    }
  }
  // Both kinds occur often enough for the test to mean something.
  EXPECT_GT(dropped, 10000);
  EXPECT_GT(kept, 10000);
}

TEST(Raster, TilesAndImageEdges) {
  // A quad covering exactly pixels [10, 150) x [5, 70): centres 10.5..149.5 lie inside
  // [10, 150]; the right and bottom edges are not top-left, so x = 150 is left out.
  const int w = 200, h = 100;
  std::vector<ScreenVertex> tris;
  AddTri(&tris, V(10, 5), V(150, 5), V(150, 70));
  AddTri(&tris, V(10, 5), V(150, 70), V(10, 70));
  const auto counts = render::CoverageCounts(tris, w, h, 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const uint32_t expect = (x >= 10 && x < 150 && y >= 5 && y < 70) ? 1 : 0;
      ASSERT_EQ(counts[size_t(y) * w + x], expect) << x << "," << y;
    }
}

TEST(Raster, BackFacesCulledOnRequest) {
  // Screen y points down: (0,0) (0,64) (64,0) runs counter-clockwise as seen on the
  // image, the front face (OpenGL's CCW in y-up window space is the same picture).
  std::vector<ScreenVertex> front, back;
  AddTri(&front, V(0, 0), V(0, 64), V(64, 0));
  AddTri(&back, V(0, 0), V(64, 0), V(0, 64));
  auto covered = [](const std::vector<uint32_t>& c) {
    uint64_t s = 0;
    for (uint32_t v : c) s += v;
    return s;
  };
  EXPECT_GT(covered(render::CoverageCounts(front, 64, 64, 1, true)), 0u);
  EXPECT_EQ(covered(render::CoverageCounts(back, 64, 64, 1, true)), 0u);
  EXPECT_EQ(covered(render::CoverageCounts(back, 64, 64, 1, false)),
            covered(render::CoverageCounts(front, 64, 64, 1, false)));
}

}  // namespace
}  // namespace fastshade
