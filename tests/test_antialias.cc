// Anti-aliasing (Scene::samples) and the transparent background, through Render: each
// pixel of a white triangle on black against its exact covered area, computed here by
// clipping the triangle to the pixel; the same bytes at any thread count and on the scalar
// reference; alpha as the share of covered samples.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "fastshade/fastshade.h"
#include "test_scenes.h"

namespace fastshade {
namespace {

using scenes::MakeModel;

struct Point {
  double x, y;
};

// Area of the triangle's part inside the pixel [px, px+1] x [py, py+1]: the triangle
// clipped to the pixel's four sides in turn (Sutherland-Hodgman), then the shoelace sum.
double CoveredArea(const Point tri[3], int px, int py) {
  std::vector<Point> poly(tri, tri + 3);
  const auto clip = [&](auto inside, auto cross) {
    std::vector<Point> out;
    for (size_t i = 0; i < poly.size(); ++i) {
      const Point a = poly[i], b = poly[(i + 1) % poly.size()];
      if (inside(a)) out.push_back(a);
      if (inside(a) != inside(b)) out.push_back(cross(a, b));
    }
    poly = out;
  };
  const auto atX = [](Point a, Point b, double x) { return Point{x, a.y + (b.y - a.y) * (x - a.x) / (b.x - a.x)}; };
  const auto atY = [](Point a, Point b, double y) { return Point{a.x + (b.x - a.x) * (y - a.y) / (b.y - a.y), y}; };
  const double x0 = px, x1 = px + 1.0, y0 = py, y1 = py + 1.0;
  clip([&](Point p) { return p.x >= x0; }, [&](Point a, Point b) { return atX(a, b, x0); });
  clip([&](Point p) { return p.x <= x1; }, [&](Point a, Point b) { return atX(a, b, x1); });
  clip([&](Point p) { return p.y >= y0; }, [&](Point a, Point b) { return atY(a, b, y0); });
  clip([&](Point p) { return p.y <= y1; }, [&](Point a, Point b) { return atY(a, b, y1); });
  double area2 = 0;
  for (size_t i = 0; i < poly.size(); ++i) {
    const Point a = poly[i], b = poly[(i + 1) % poly.size()];
    area2 += a.x * b.y - b.x * a.y;
  }
  return std::abs(area2) / 2;
}

// A white triangle (ambient 1 on a material of ambient 1, no lights, flat shading) on
// black, in the plane z = 0 seen head-on; vertex k at angle turn + corner[k] on a circle.
// 150 pixels a side: 3 x 3 tiles, of which the corner ones hold triangles in some sample
// passes only, as the triangle turns (the passes' blank tiles, render/frame.h).
Scene WhiteTriangle(double turnDeg, int samples) {
  Scene scene;
  scene.width = scene.height = 150;
  scene.background = {0, 0, 0};
  scene.ambient = {1, 1, 1};
  scene.lights.clear();
  scene.camera = Camera{{0, 0, 3}, {0, 0, 0}, {0, 1, 0}, 40, 0.1f, 10};
  scene.shading.model = ShadingModel::kFlat;
  scene.cull = CullMode::kNone;
  scene.samples = samples;
  Mesh mesh;
  const double corner[3] = {0, 107, 229};  // uneven, so the three edges lie at different angles
  for (double c : corner) {
    const double a = (turnDeg + c) * std::numbers::pi / 180;
    mesh.positions.push_back({float(0.95 * std::cos(a)), float(0.95 * std::sin(a)), 0});
    mesh.normals.push_back({0, 0, 1});
  }
  mesh.indices = {0, 1, 2};
  Model model = MakeModel(std::move(mesh), "triangle");
  model.material.ambient = {1, 1, 1};
  model.material.diffuse = model.material.specular = {0, 0, 0};
  scene.models = {std::move(model)};
  return scene;
}

// The triangle's corners in pixels as the renderer places them: the frame's projection
// and viewport, snapped to the 1/256-pixel grid setup snaps to.
void ScreenTriangle(const Scene& scene, Point out[3]) {
  const FrameCamera frame = ComputeFrameCamera(scene);
  const Mat4 clipFromWorld = frame.clipFromView * frame.viewFromWorld;
  for (int k = 0; k < 3; ++k) {
    const Vec3 p = scene.models[0].mesh.positions[size_t(k)];
    const Vec4 c = clipFromWorld * Vec4{p.x, p.y, p.z, 1};
    const double x = (c.x / c.w * 0.5 + 0.5) * scene.width, y = (0.5 - c.y / c.w * 0.5) * scene.height;
    out[k] = {std::lrint(x * 256) / 256.0, std::lrint(y * 256) / 256.0};
  }
}

struct CoverageError {
  double rms = 0;  // over edge pixels (exact area strictly between 0 and 1)
  size_t edgePixels = 0;
  size_t wrongInside = 0;  // pixels wholly inside that are not 255, or wholly outside that are not 0
};

// The triangle turned by every 5 degrees over 120 (its edges then take every direction
// in steps of 5 degrees or less), rendered with `samples`.
CoverageError MeasureCoverage(int samples) {
  CoverageError e;
  double sum2 = 0;
  for (int turn = 0; turn < 120; turn += 5) {
    const Scene scene = WhiteTriangle(turn, samples);
    const Image image = Render(scene);
    Point tri[3];
    ScreenTriangle(scene, tri);
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x) {
        const double area = CoveredArea(tri, x, y), value = image.Pixel(x, y)[0] / 255.0;
        EXPECT_EQ(image.Pixel(x, y)[0], image.Pixel(x, y)[1]);
        if (area <= 1e-9) {
          e.wrongInside += value != 0;
        } else if (area >= 1 - 1e-9) {
          e.wrongInside += value != 1;
        } else {
          sum2 += (value - area) * (value - area);
          ++e.edgePixels;
        }
      }
  }
  e.rms = std::sqrt(sum2 / double(e.edgePixels));
  return e;
}

// The figures of the issue: one sample about 0.28, the 4-sample rotated grid about 0.10
// (at most 0.12), 16 samples about 0.04 (at most 0.05); more samples never worse.
TEST(AntiAliasing, EdgePixelsApproachTheirCoveredArea) {
  double previous = 1;
  for (int samples : kSampleCounts) {
    SCOPED_TRACE(samples);
    const CoverageError e = MeasureCoverage(samples);
    RecordProperty("rms_" + std::to_string(samples), std::to_string(e.rms));
    std::printf("samples %2d: RMS error %.4f over %zu edge pixels\n", samples, e.rms, e.edgePixels);
    EXPECT_GT(e.edgePixels, 6000u);
    EXPECT_EQ(e.wrongInside, 0u);  // a sample lies inside the pixel, so only edge pixels blend
    EXPECT_LT(e.rms, previous);
    previous = e.rms;
    if (samples == 1) {
      EXPECT_GT(e.rms, 0.2);
    }  // the measure sees aliasing
    if (samples == 4) {
      EXPECT_LE(e.rms, 0.12);
    }
    if (samples == 16) {
      EXPECT_LE(e.rms, 0.05);
    }
  }
}

// Every sample count and a transparent background give the same bytes on 1 and 2 threads
// and on the scalar reference kernels, for every shading model.
TEST(AntiAliasing, SameBytesAtAnyThreadCountAndOnTheScalarReference) {
  for (ShadingModel model : {ShadingModel::kFlat, ShadingModel::kGouraud, ShadingModel::kPhong})
    for (int samples : {2, 4, 16})
      for (BackgroundMode mode : {BackgroundMode::kOpaque, BackgroundMode::kTransparent}) {
        SCOPED_TRACE(testing::Message() << ToString(model) << " samples " << samples << " mode " << int(mode));
        Scene scene = scenes::SphereOnPlane(150, 100, model);
        scene.samples = samples;
        scene.background_mode = mode;
        RenderOptions one, two, scalar;
        one.threads = 1;
        two.threads = 2;
        scalar.scalar_reference = true;
        const Image a = Render(scene, one), b = Render(scene, two), c = Render(scene, scalar);
        EXPECT_EQ(a.rgb, b.rgb);
        EXPECT_EQ(a.rgb, c.rgb);
        EXPECT_EQ(a.alpha, b.alpha);
        EXPECT_EQ(a.alpha, c.alpha);
        EXPECT_EQ(a.alpha.size(), mode == BackgroundMode::kTransparent ? a.rgb.size() / 3 : 0u);
      }
}

// One sample is the one-sample frame of before, whether or not the scene names it.
TEST(AntiAliasing, OneSampleIsTheSingleSampleFrame) {
  Scene scene = scenes::SphereOnPlane(120, 90, ShadingModel::kPhong);
  const Image unset = Render(scene);
  scene.samples = 1;
  EXPECT_EQ(Render(scene).rgb, unset.rgb);
  EXPECT_TRUE(Render(scene).alpha.empty());
  scene.samples = 4;
  EXPECT_NE(Render(scene).rgb, unset.rgb);
}

// Transparent: alpha is the rounded share of covered samples, the colour the covered
// samples' mean; composited over the background it gives the opaque picture to within the
// roundings: for k of n samples covered with sum S, the colour's rounding moves the
// composite by at most 0.5 k/n, alpha's (0.5/255) by at most 0.5, the opaque mean's by 0.5.
TEST(AntiAliasing, TransparentBackgroundIsCoverageAsAlpha) {
  for (int samples : {1, 4}) {
    SCOPED_TRACE(samples);
    Scene scene = scenes::SphereOnPlane(160, 120, ShadingModel::kPhong);
    scene.models.pop_back();  // the sphere alone, with background around it
    scene.samples = samples;
    scene.background = {0.2f, 0.4f, 0.6f};
    const Image opaque = Render(scene);
    scene.background_mode = BackgroundMode::kTransparent;
    const Image clear = Render(scene);
    ASSERT_EQ(clear.alpha.size(), size_t(scene.width) * scene.height);
    size_t partial = 0, empty = 0, full = 0;
    for (size_t i = 0; i < clear.alpha.size(); ++i) {
      const int a = clear.alpha[i];
      // round(255 k / n) for k covered samples of n
      bool possible = false;
      for (int k = 0; k <= samples; ++k) possible = possible || a == (255 * k + samples / 2) / samples;
      EXPECT_TRUE(possible) << a;
      empty += a == 0;
      full += a == 255;
      partial += a != 0 && a != 255;
      const float bg[3] = {0.2f, 0.4f, 0.6f};
      for (int c = 0; c < 3; ++c) {
        if (a == 0) {
          EXPECT_EQ(clear.rgb[i * 3 + c], 0);
        }
        if (a == 255) {
          EXPECT_EQ(clear.rgb[i * 3 + c], opaque.rgb[i * 3 + c]);
        }
        const double over = clear.rgb[i * 3 + c] * (a / 255.0) + std::lround(bg[c] * 255) * (1 - a / 255.0);
        EXPECT_NEAR(over, opaque.rgb[i * 3 + c], 1.5) << "pixel " << i << " channel " << c;
      }
    }
    EXPECT_GT(empty, 1000u);
    EXPECT_GT(full, 1000u);
    if (samples == 1) {
      EXPECT_EQ(partial, 0u);
    }
    if (samples == 4) {
      EXPECT_GT(partial, 100u);
    }
  }
}

TEST(AntiAliasing, OtherSampleCountsAreRefused) {
  Scene scene = scenes::SphereOnPlane(32, 32, ShadingModel::kFlat);
  for (int samples : {0, 3, 5, 32, -4}) {
    scene.samples = samples;
    try {
      Render(scene);
      ADD_FAILURE() << samples << " samples rendered";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("samples must be 1, 2, 4, 8 or 16"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace fastshade
