// The Gouraud methods of METHODS.md §1–§3 (increments, evenodd, lanes, sierpinski) against
// the per-pixel plane evaluation (reference) at the level of set-up triangles: the same
// pixels, values within their bound, watertight meshes, the same bytes on every SIMD target
// as their scalar references, a 16384-pixel span, and the Sierpinski split's exactness on
// its own. Whole frames of every method: test_methods.cc.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <memory>
#include <numbers>
#include <random>
#include <vector>

#include "fastshade/fastshade.h"
#include "hwy/aligned_allocator.h"
#include "hwy/targets.h"
#include "hwy/tests/hwy_gtest.h"
#include "raster/setup.h"
#include "raster/sierpinski.h"
#include "render/frame.h"
#include "shade/gouraud_fixed.h"
#include "shade/methods.h"
#include "screen_meshes.h"
#include "test_scenes.h"

namespace fastshade {
namespace {

using raster::ScreenVertex;
using raster::TriangleSetup;
using shade::Method;

// The Gouraud methods that shade set-up triangles as they are (the registry's; highlight
// splits them first, in the triangle stage, and is tested in test_highlights.cc).
std::vector<Method> SpanMethods() {
  std::vector<Method> methods;
  for (const shade::MethodInfo& m : shade::MethodsOf(ShadingModel::kGouraud))
    if (m.triangleStage == shade::TriangleStage::kSetUp) methods.push_back(m.id);
  return methods;
}
const std::vector<Method> kMethods = SpanMethods();
std::string Name(Method m) { return std::string(shade::Info(m).name); }

ScreenVertex V(double x, double y, float z, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  ScreenVertex v{};
  v.x = float(x);
  v.y = float(y);
  v.z = z;
  v.invW = 1.0f;
  for (int k = 0; k < 3; ++k) v.attr[k] = u(rng);
  return v;
}

// Triangles shaded alone, tile by tile, through the frame's tile workers (SIMD or the
// scalar reference) into a W x H RGBA image (0 where nothing was drawn: the background is
// 0 and every shaded pixel has alpha 255).
class TileHarness {
 public:
  static constexpr int kW = 512, kH = 384;
  TileHarness() : image_(size_t(kW) * kH), rgb_(size_t(kW) * kH * 3), buffer_(new raster::TileBuffer) {
    shading_.method = Method::kGouraudReference;
    shading_.background = 0;
  }

  // Shades `tris` (in order, depth-tested) with `method`; returns the pixels shaded. The
  // image keeps the result over the union of the triangles' tiles (other pixels are stale).
  uint64_t Shade(const std::vector<TriangleSetup>& tris, Method method, bool scalar) {
    shading_.method = method;
    chunk_.tris.Assign(tris);
    raster::BinTriangles(grid_, &chunk_);
    const render::TileContext ctx{&shading_, &chunk_, 1, grid_, {.rgb = rgb_.data(), .pass = {}}};
    uint64_t shaded = 0;
    for (int t = 0; t < grid_.Count(); ++t) {
      if (chunk_.offsets[t] == chunk_.offsets[t + 1]) continue;
      shaded += scalar ? render::ShadeTileReference(ctx, t, buffer_.get()) : render::ShadeTile(ctx, t, buffer_.get());
      const raster::TileRect r = grid_.Bounds(t);
      for (int y = r.y0; y < r.y1; ++y)
        for (int x = r.x0; x < r.x1; ++x) image_[size_t(y) * kW + x] = buffer_->ColorRow(y)[x];
    }
    return shaded;
  }
  uint32_t At(int x, int y) const { return image_[size_t(y) * kW + x]; }
  const std::vector<uint32_t>& image() const { return image_; }

 private:
  shade::FrameShading shading_;
  raster::TileGrid grid_ = raster::TileGrid::ForImage(kW, kH);
  raster::BinnedChunk chunk_;
  std::vector<uint32_t> image_;
  std::vector<uint8_t> rgb_;
  std::unique_ptr<raster::TileBuffer> buffer_;
};

bool SetUpTriangle(const ScreenVertex v[3], TriangleSetup* tri) {
  raster::SetupOptions o;
  o.numPlanes = 3;
  if (raster::SetupTriangle(v, TileHarness::kW, TileHarness::kH, o, tri) != raster::SetupResult::kOk) return false;
  tri->flatColor = 0;
  tri->material = 0;
  return true;
}

// Random triangles of every kind: tiny, small, medium, large and huge (reaching far
// outside the image), slivers, vertices on whole pixels, on pixel centres and anywhere in
// between, odd and even edge lengths, both windings.
class TriangleGenerator {
 public:
  explicit TriangleGenerator(uint32_t seed) : rng_(seed) {}
  void Next(ScreenVertex v[3]) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double kind = u(rng_);
    double size;
    if (kind < 0.35) size = 0.3 + 4 * u(rng_);
    else if (kind < 0.70) size = 4 + 30 * u(rng_);
    else if (kind < 0.92) size = 30 + 100 * u(rng_);
    else if (kind < 0.99) size = 130 + 250 * u(rng_);
    else size = 600 + 3000 * u(rng_);
    const double cx = -40 + (TileHarness::kW + 80) * u(rng_), cy = -40 + (TileHarness::kH + 80) * u(rng_);
    double x[3], y[3];
    const int snap = int(u(rng_) * 4);  // 0: anywhere, 1: whole pixels, 2: pixel centres, 3: 1/256
    for (int i = 0; i < 3; ++i) {
      x[i] = cx + size * (u(rng_) - 0.5);
      y[i] = cy + size * (u(rng_) - 0.5);
    }
    if (u(rng_) < 0.15) {  // a sliver: the third vertex near the line of the other two
      const double t = u(rng_), off = (u(rng_) - 0.5) * (u(rng_) < 0.5 ? 0.2 : 2.0);
      const double dx = x[1] - x[0], dy = y[1] - y[0], len = std::max(1e-9, std::hypot(dx, dy));
      x[2] = x[0] + t * dx - off * dy / len;
      y[2] = y[0] + t * dy + off * dx / len;
    }
    if (u(rng_) < 0.3) {  // whole edge lengths, odd or even, from vertex 0
      for (int i = 1; i < 3; ++i) {
        x[i] = x[0] + std::round(x[i] - x[0]);
        y[i] = y[0] + std::round(y[i] - y[0]);
      }
    }
    for (int i = 0; i < 3; ++i) {
      if (snap == 1) x[i] = std::round(x[i]), y[i] = std::round(y[i]);
      if (snap == 2) x[i] = std::floor(x[i]) + 0.5, y[i] = std::floor(y[i]) + 0.5;
      if (snap == 3) x[i] = std::round(x[i] * 256) / 256, y[i] = std::round(y[i] * 256) / 256;
    }
    std::uniform_real_distribution<float> z(0.05f, 0.95f);
    for (int i = 0; i < 3; ++i) v[i] = V(x[i], y[i], z(rng_), rng_);
  }

 private:
  std::mt19937 rng_;
};

int ChannelDiff(uint32_t a, uint32_t b) {
  int m = 0;
  for (int s = 0; s < 24; s += 8) m = std::max(m, std::abs(int((a >> s) & 255) - int((b >> s) & 255)));
  return m;
}

TEST(GouraudMethods, RandomTrianglesSamePixelsWithinOneStep) {
  TileHarness reference, method;
  TriangleGenerator gen(20240611);
  const int kTriangles = 100000;
  shade::GetSierpinskiCounters().Reset();
  int done = 0, tries = 0;
  uint64_t pixels = 0;
  int worst[shade::kNumMethods] = {};
  while (done < kTriangles) {
    ASSERT_LT(++tries, 4 * kTriangles);
    ScreenVertex v[3];
    gen.Next(v);
    TriangleSetup tri;
    if (!SetUpTriangle(v, &tri)) continue;
    ++done;
    const std::vector<TriangleSetup> one{tri};
    const uint64_t n = reference.Shade(one, Method::kGouraudReference, false);
    pixels += n;
    for (Method m : kMethods) {
      if (m == Method::kGouraudReference) continue;
      ASSERT_EQ(method.Shade(one, m, false), n) << Name(m) << " triangle " << done;
      for (int y = tri.minY; y < tri.maxY; ++y)
        for (int x = tri.minX; x < tri.maxX; ++x) {
          const uint32_t a = reference.At(x, y), b = method.At(x, y);
          if (a == b) continue;
          ASSERT_EQ(a >> 24, b >> 24) << Name(m) << ": pixel (" << x << ", " << y << ") of triangle " << done
                                      << (a >> 24 ? " missing" : " extra");
          const int d = ChannelDiff(a, b);
          worst[int(m)] = std::max(worst[int(m)], d);
          ASSERT_LE(d, shade::Info(m).bound.levels) << Name(m) << ": pixel (" << x << ", " << y << ") of triangle " << done;
        }
    }
  }
  const shade::SierpinskiCounters& c = shade::GetSierpinskiCounters();
  std::printf("%d triangles, %llu pixels; worst difference in 8-bit steps:", done, (unsigned long long)pixels);
  for (Method m : kMethods) std::printf(" %s %d", Name(m).c_str(), worst[int(m)]);
  std::printf("\nsierpinski: %llu triangles, %llu fallbacks, %llu replayed pixels, %llu leftover pixels\n",
              (unsigned long long)c.triangles.load(), (unsigned long long)c.fallbacks.load(),
              (unsigned long long)c.replayedPixels.load(), (unsigned long long)c.leftoverPixels.load());
  EXPECT_EQ(c.triangles.load(), uint64_t(done));
  // The split must do real work: most pixels come from the replay.
  EXPECT_GT(c.replayedPixels.load(), 4 * c.leftoverPixels.load());
}

// Per compiled SIMD target (Highway's parametric tests: the target is set up and reset
// around each test, whatever it asserts).
class GouraudPerTarget : public hwy::TestWithParamTarget {};
HWY_TARGET_INSTANTIATE_TEST_SUITE_P(GouraudPerTarget);

// Every method writes the same bytes as its scalar reference.
TEST_P(GouraudPerTarget, TileKernelsMatchScalarReference) {
  TileHarness simd, scalar;
  TriangleGenerator gen(7);
  std::vector<std::vector<TriangleSetup>> batches;
  for (int b = 0; b < 60; ++b) {
    std::vector<TriangleSetup> tris;
    while (tris.size() < 40) {
      ScreenVertex v[3];
      gen.Next(v);
      TriangleSetup tri;
      if (SetUpTriangle(v, &tri)) tris.push_back(tri);
    }
    batches.push_back(std::move(tris));
  }
  for (Method m : kMethods)
    for (const auto& tris : batches) {
      ASSERT_EQ(simd.Shade(tris, m, false), scalar.Shade(tris, m, true)) << Name(m);
      // Shade() leaves both images valid over the same tiles.
      for (size_t i = 0; i < simd.image().size(); ++i) ASSERT_EQ(simd.image()[i], scalar.image()[i]) << Name(m) << " pixel " << i;
    }
}

// A jittered grid (screen_meshes.h) whose vertices carry random colours.
std::vector<ScreenVertex> JitteredGrid(int cols, int rows, double x0, double y0, double x1, double y1, double jitter,
                                       uint32_t seed) {
  return scenes::JitteredGrid(cols, rows, x0, y0, x1, y1, jitter, seed,
                              [](double x, double y, std::mt19937& rng) { return V(x, y, 0.5f, rng); });
}

// The mesh covers the image; each triangle is nearer than the one before, so every write
// passes the depth test: exactly once means every pixel drawn and as many writes as pixels.
void ExpectWatertight(std::vector<ScreenVertex> verts, const char* what) {
  std::vector<TriangleSetup> tris;
  for (size_t i = 0; i < verts.size(); i += 3) {
    for (int k = 0; k < 3; ++k) verts[i + k].z = 0.9f - 0.8f * float(i) / float(verts.size());
    TriangleSetup tri;
    if (SetUpTriangle(&verts[i], &tri)) tris.push_back(tri);
  }
  TileHarness h;
  for (Method m : kMethods) {
    SCOPED_TRACE(std::string(what) + " " + Name(m));
    const uint64_t shaded = h.Shade(tris, m, false);
    int holes = 0;
    for (uint32_t c : h.image()) holes += (c >> 24) == 0;
    EXPECT_EQ(holes, 0);
    EXPECT_EQ(shaded, uint64_t(TileHarness::kW) * TileHarness::kH) << "pixels written more than once";
    EXPECT_EQ(h.Shade(tris, m, true), shaded) << "scalar reference";
  }
}

TEST(GouraudMethods, SharedEdgeMeshesStayWatertight) {
  const double W = TileHarness::kW, H = TileHarness::kH;
  int seed = 1;
  for (int cells : {2, 5, 17, 64, 200}) {
    ExpectWatertight(JitteredGrid(cells, cells, -3.3, -2.7, W + 4.1, H + 3.9, 0.24, seed++),
                     ("jittered grid " + std::to_string(cells)).c_str());
  }
  // Vertices on pixel centres: the fill rule alone decides many pixels.
  ExpectWatertight(JitteredGrid(16, 12, -8.5, -8.5, W + 7.5, H + 7.5, 0.0, 1), "centre-aligned grid");
  ExpectWatertight(JitteredGrid(7, 5, -1.0, -1.0, W + 1.0, H + 1.0, 0.0, 1), "whole-pixel grid");
  // A fan around a shared vertex.
  std::mt19937 rng(5);
  std::vector<ScreenVertex> fan;
  const int n = 61;
  for (int i = 0; i < n; ++i) {
    const double a0 = 2 * std::numbers::pi * i / n, a1 = 2 * std::numbers::pi * (i + 1) / n;
    fan.push_back(V(201.37, 150.5, 0.5f, rng));
    fan.push_back(V(256 + 800 * std::cos(a0), 192 + 800 * std::sin(a0), 0.5f, rng));
    fan.push_back(V(256 + 800 * std::cos(a1), 192 + 800 * std::sin(a1), 0.5f, rng));
  }
  ExpectWatertight(fan, "fan");
}

// The split alone: the pieces, replayed, are exactly the pixels of T' and T0's turned
// traversal is exactly the middle piece, for every split the random triangles choose.
TEST(Sierpinski, PiecesPartitionTheLatticeTriangle) {
  TriangleGenerator gen(99);
  int checked = 0;
  for (int t = 0; t < 3000; ++t) {
    ScreenVertex v[3];
    gen.Next(v);
    TriangleSetup tri;
    if (!SetUpTriangle(v, &tri)) continue;
    raster::SierpinskiSplit s;
    if (!raster::MakeSierpinskiSplit(tri, &s)) continue;
    // Recovered vertices reproduce the triangle's edges.
    int64_t x[3], y[3];
    raster::TriangleVertices(tri, x, y);
    for (int i = 0; i < 3; ++i) {
      const int a = (i + 1) % 3, b = (i + 2) % 3;
      ASSERT_EQ(tri.edges.stepX[i], (y[a] - y[b]) * raster::kSubpixel);
      ASSERT_EQ(tri.edges.stepY[i], (x[b] - x[a]) * raster::kSubpixel);
    }
    auto inside = [](const raster::EdgeSetup& e, int px, int py) {
      for (int i = 0; i < 3; ++i)
        if (e.e00[i] + e.stepX[i] * px + e.stepY[i] * py < 0) return false;
      return true;
    };
    // T''s box: the union of the pieces' boxes.
    int bx0 = s.t0Box[0], by0 = s.t0Box[1], bx1 = s.t0Box[2], by1 = s.t0Box[3];
    for (int k = 1; k < 3; ++k) {
      bx0 = std::min(bx0, s.t0Box[0] + s.tx[k]), bx1 = std::max(bx1, s.t0Box[2] + s.tx[k]);
      by0 = std::min(by0, s.t0Box[1] + s.ty[k]), by1 = std::max(by1, s.t0Box[3] + s.ty[k]);
    }
    if (int64_t(bx1 - bx0) * (by1 - by0) > 40000) continue;
    ++checked;
    // Count, for each pixel around T', how many pieces claim it.
    for (int qy = by0 - 4; qy < by1 + 4; ++qy)
      for (int qx = bx0 - 4; qx < bx1 + 4; ++qx) {
        int claims = 0;
        for (int k = 0; k < 3; ++k) claims += inside(s.t0, qx - s.tx[k], qy - s.ty[k]);
        claims += inside(s.t0Turned, s.cx - 1 - qx, s.cy - 1 - qy);
        ASSERT_EQ(claims, inside(s.whole, qx, qy) ? 1 : 0) << "triangle " << t << " pixel " << qx << "," << qy;
      }
  }
  EXPECT_GT(checked, 500);
}

// Spans of 16384 pixels (the largest image width) over six ramps, from two starts.
struct LongSpan {
  TriangleSetup tri;
  int x0;
  static constexpr int kLen = 16384;
  static constexpr int kY = 7;  // the row value carries ΔI_v·7 into every pixel
};
std::vector<LongSpan> LongSpans() {
  struct Ramp {
    float a0, ax;
  };
  const Ramp ramps[] = {{0.0f, 1.0f / 16383}, {1.0f, -1.0f / 16383}, {0.25f, 0.5f / 16384},
                        {0.0f, 1.0f / 4096},  {0.123456f, 0.7654321f / 16384}, {0.9f, -0.000031f}};
  std::vector<LongSpan> spans;
  for (const Ramp& ramp : ramps)
    for (int x0 : {0, 3}) {
      LongSpan s{};
      s.tri.ox = 0, s.tri.oy = 0;
      s.tri.depth = {0.5f, 0, 0};
      for (int k = 0; k < 3; ++k) s.tri.planes[k] = {ramp.a0 + 0.01f * k, ramp.ax * (1 - 0.1f * k), 0.001f};
      s.x0 = x0;
      spans.push_back(s);
    }
  return spans;
}

// Shades one long span with `method` (SIMD or the scalar reference) into cleared rows.
uint64_t ShadeLongSpan(const LongSpan& s, Method method, bool scalar, uint32_t* color, float* depth) {
  std::fill_n(color, LongSpan::kLen + 64, 0u);
  std::fill_n(depth, LongSpan::kLen + 64, 1.0f);
  return scalar ? shade::ShadeGouraudSpanReference(method, s.tri, LongSpan::kY, s.x0, LongSpan::kLen, color, depth)
                : shade::ShadeGouraudSpan(method, s.tri, LongSpan::kY, s.x0, LongSpan::kLen, color, depth);
}

// §1: the error of the stepped fixed-point value does not grow along a span; a
// 16384-pixel span stays within the method's bound (one 8-bit step) of the per-pixel float
// evaluation, on the span shaders themselves (not clipped to tiles).
TEST(GouraudMethods, LongSpanStaysWithinOneStep) {
  constexpr int kLen = LongSpan::kLen;
  auto color = hwy::AllocateAligned<uint32_t>(kLen + 64);
  auto depth = hwy::AllocateAligned<float>(kLen + 64);
  auto expect = hwy::AllocateAligned<uint32_t>(kLen + 64);
  auto expectDepth = hwy::AllocateAligned<float>(kLen + 64);
  for (const LongSpan& span : LongSpans()) {
    const TriangleSetup& tri = span.tri;
    ShadeLongSpan(span, Method::kGouraudReference, true, expect.get(), expectDepth.get());
    for (Method m : kMethods) {
      if (m == Method::kSierpinski) continue;  // a triangle method; its spans are lanes'
      ShadeLongSpan(span, m, true, color.get(), depth.get());
      int worst = 0;
      for (int x = span.x0; x < kLen; ++x) {
        worst = std::max(worst, ChannelDiff(color[x], expect[x]));
        // Against the exact plane of the same float coefficients (double).
        for (int k = 0; k < 3; ++k) {
          const double exact = 255.0 * (double(tri.planes[k].a0) + double(tri.planes[k].ay) * LongSpan::kY +
                                        double(tri.planes[k].ax) * x);
          const int byte = int((color[x] >> (8 * k)) & 255);
          ASSERT_LE(std::abs(byte - std::clamp(exact, 0.0, 255.0)), 0.5 + 0.02) << Name(m) << " x " << x << " channel " << k;
        }
      }
      EXPECT_LE(worst, shade::Info(m).bound.levels) << Name(m) << " ramp " << tri.planes[0].a0 << " + " << tri.planes[0].ax << "·x";
    }
  }
}

// ...and every SIMD target writes the scalar reference's bytes there.
TEST_P(GouraudPerTarget, LongSpanMatchesScalarReference) {
  constexpr int kLen = LongSpan::kLen;
  auto color = hwy::AllocateAligned<uint32_t>(kLen + 64);
  auto depth = hwy::AllocateAligned<float>(kLen + 64);
  auto expect = hwy::AllocateAligned<uint32_t>(kLen + 64);
  for (const LongSpan& span : LongSpans())
    for (Method m : kMethods) {
      if (m == Method::kSierpinski) continue;
      ShadeLongSpan(span, m, true, expect.get(), depth.get());
      ASSERT_EQ(ShadeLongSpan(span, m, false, color.get(), depth.get()), uint64_t(kLen - span.x0)) << Name(m);
      for (int x = 0; x < kLen; ++x) ASSERT_EQ(color[x], expect[x]) << Name(m) << " x " << x;
    }
}

}  // namespace
}  // namespace fastshade
