// Meshes and scenes built in code for the tests: analytic shapes with exact normals.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "fastshade/fastshade.h"

namespace fastshade::scenes {

// UV sphere of radius r centred at the origin, normals = positions / r, CCW outside.
inline Mesh UvSphere(int rings, int segments, float r = 1.0f) {
  Mesh m;
  for (int i = 0; i <= rings; ++i) {
    const double theta = std::numbers::pi * i / rings;
    for (int j = 0; j <= segments; ++j) {
      const double phi = 2 * std::numbers::pi * j / segments;
      const Vec3 n{float(std::sin(theta) * std::cos(phi)), float(std::cos(theta)), float(-std::sin(theta) * std::sin(phi))};
      m.positions.push_back(n * r);
      m.normals.push_back(n);
    }
  }
  auto idx = [&](int i, int j) { return uint32_t(i * (segments + 1) + j); };
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      const uint32_t a = idx(i, j), b = idx(i + 1, j), c = idx(i + 1, j + 1), d = idx(i, j + 1);
      if (i != 0) m.indices.insert(m.indices.end(), {a, b, d});
      if (i != rings - 1) m.indices.insert(m.indices.end(), {b, c, d});
    }
  return m;
}

// A square in the plane y = 0, [-s, s]^2, n x n quads, normals +y, CCW seen from above.
inline Mesh GroundPlane(float s, int n) {
  Mesh m;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      m.positions.push_back({-s + 2 * s * j / n, 0.0f, -s + 2 * s * i / n});
      m.normals.push_back({0, 1, 0});
    }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const uint32_t a = i * (n + 1) + j, b = a + 1, c = a + n + 1, d = c + 1;
      m.indices.insert(m.indices.end(), {a, c, b, b, c, d});
    }
  return m;
}

// Vertex colours (Mesh::colors) on every model of the scene, varying smoothly with the
// position: each channel 0.5 + 0.45 sin(3 p + phase), inside [0, 1].
inline void PaintByPosition(Scene& scene) {
  for (Model& model : scene.models) {
    model.mesh.colors.clear();
    for (const Vec3& p : model.mesh.positions)
      model.mesh.colors.push_back({0.5f + 0.45f * std::sin(3 * p.x), 0.5f + 0.45f * std::sin(3 * p.y + 1),
                                   0.5f + 0.45f * std::sin(3 * p.z + 2)});
  }
}

inline Model MakeModel(Mesh mesh, const std::string& name) {
  Model model;
  model.mesh = std::move(mesh);
  model.source = name;
  return model;
}

// A small scene exercising everything: a sphere on a plane, two lights, a camera.
inline Scene SphereOnPlane(int width, int height, ShadingModel shading) {
  Scene s;
  s.width = width;
  s.height = height;
  s.camera = Camera{{1.5f, 1.6f, 3.2f}, {0, 0.4f, 0}, {0, 1, 0}, 45, 0.1f, 50};
  s.lights = {{{0.3f, 0.8f, 0.6f}, {1, 1, 1}}, {{-0.6f, 0.2f, 0.3f}, {0.3f, 0.3f, 0.4f}}};
  Model sphere = MakeModel(UvSphere(24, 48, 0.8f), "sphere");
  sphere.transform.translate = {0, 0.8f, 0};
  Model ground = MakeModel(GroundPlane(3, 6), "ground");
  ground.material.diffuse = ground.material.ambient = {0.5f, 0.55f, 0.6f};
  ground.material.shininess = 8;
  s.models = {std::move(sphere), std::move(ground)};
  s.shading.model = shading;
  return s;
}

// ---- image comparisons ----

inline int MaxDiff(const Image& a, const Image& b) {
  int m = 0;
  for (size_t i = 0; i < a.rgb.size(); ++i) m = std::max(m, std::abs(int(a.rgb[i]) - int(b.rgb[i])));
  return m;
}

inline double Psnr(const Image& a, const Image& b) {
  double se = 0;
  for (size_t i = 0; i < a.rgb.size(); ++i) {
    const double d = double(a.rgb[i]) - double(b.rgb[i]);
    se += d * d;
  }
  if (se == 0) return INFINITY;
  return 10 * std::log10(255.0 * 255.0 / (se / double(a.rgb.size())));
}

#ifdef FASTSHADE_TEST_DATA  // the tests' data folder (benchmarks include this header too)
// The standard scenes of the Phong comparisons (specular evaluators, Phong methods): the
// teapot, a sphere on a plane and the bunny at small sizes, and exponents 30 to 1000; all
// set to Phong, method exact.
inline std::vector<std::pair<std::string, Scene>> StandardScenes() {
  std::vector<std::pair<std::string, Scene>> s;
  Scene teapot = BuiltinScene();
  teapot.width = 640, teapot.height = 360;
  s.push_back({"teapot", teapot});
  s.push_back({"sphere-on-plane", SphereOnPlane(640, 480, ShadingModel::kPhong)});
  const std::string bunny = std::string(FASTSHADE_TEST_DATA) + "/../../bench/models/bunny.obj";
  if (std::filesystem::exists(bunny)) {
    Scene b = SceneFromModel(bunny);
    b.width = 640, b.height = 480;
    s.push_back({"bunny", b});
  }
  // Exponents that are not powers of two (Lyon's form with 2^j = n is exact t^n).
  Scene sphere100 = SphereOnPlane(640, 480, ShadingModel::kPhong);
  sphere100.models[0].material.shininess = 100, sphere100.models[1].material.shininess = 30;
  s.push_back({"sphere n=100,30", sphere100});
  Scene teapot1000 = teapot;
  for (Model& m : teapot1000.models) m.material.shininess = 1000;
  s.push_back({"teapot n=1000", teapot1000});
  for (auto& [name, scene] : s) scene.shading.model = ShadingModel::kPhong, scene.shading.method = "exact";
  return s;
}
#endif  // FASTSHADE_TEST_DATA

// Large smooth triangles, where the blocked Phong methods take their cheap form: a coarse
// sphere (960 triangles) filling the frame, the same with a sharp highlight (n = 512), and
// an analytic one (exact normals, 16k triangles); Phong, method exact.
inline std::vector<std::pair<std::string, Scene>> LargeTriangleScenes() {
  std::vector<std::pair<std::string, Scene>> s;
  for (auto [name, rings, segments] : {std::tuple{"coarse sphere", 16, 32}, std::tuple{"analytic sphere", 64, 128}}) {
    Scene scene;
    scene.width = 640, scene.height = 480;
    scene.camera = Camera{{0, 0, 2.6f}, {0, 0, 0}, {0, 1, 0}, 45, 0.1f, 10};
    scene.lights = {{{0.4f, 0.5f, 0.8f}, {1, 1, 1}}, {{-0.7f, -0.2f, 0.4f}, {0.3f, 0.3f, 0.45f}}};
    scene.models = {MakeModel(UvSphere(rings, segments), name)};
    scene.shading.model = ShadingModel::kPhong;
    s.push_back({name, scene});
  }
  Scene sharp = s[0].second;
  sharp.models[0].material.shininess = 512;
  s.push_back({"coarse sphere n=512", sharp});
  return s;
}

}  // namespace fastshade::scenes
