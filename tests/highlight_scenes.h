// The scenes of docs/HIGHLIGHTS.md, shared by tests/test_highlights.cc and
// bench/highlight_report.cc: a coarse icosphere lit so that one highlight lies inside a
// face and one on an edge, the bunny, and the standard scenes of adaptive shading.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "fastshade/fastshade.h"
#include "test_scenes.h"  // StandardScenes, SphereOnPlane

// The repository root (tests: from their data folder).
#ifndef FASTSHADE_SOURCE_DIR
#define FASTSHADE_SOURCE_DIR FASTSHADE_TEST_DATA "/../.."
#endif

namespace fastshade::scenes {

// Icosahedron subdivided `levels` times (20·4^levels faces: 80, 320), radius 1, normals =
// positions, counter-clockwise outside, every vertex shared by its faces.
inline Mesh Icosphere(int levels) {
  const float p = (1.0f + std::sqrt(5.0f)) / 2.0f;
  Mesh m;
  for (Vec3 v : {Vec3{-1, p, 0}, Vec3{1, p, 0}, Vec3{-1, -p, 0}, Vec3{1, -p, 0}, Vec3{0, -1, p}, Vec3{0, 1, p},
                 Vec3{0, -1, -p}, Vec3{0, 1, -p}, Vec3{p, 0, -1}, Vec3{p, 0, 1}, Vec3{-p, 0, -1}, Vec3{-p, 0, 1}})
    m.positions.push_back(Normalize(v));
  m.indices = {0, 11, 5, 0, 5, 1, 0, 1, 7, 0, 7, 10, 0, 10, 11, 1, 5, 9, 5, 11, 4, 11, 10, 2, 10, 7, 6, 7, 1, 8,
               3, 9, 4, 3, 4, 2, 3, 2, 6, 3, 6, 8, 3, 8, 9, 4, 9, 5, 2, 4, 11, 6, 2, 10, 8, 6, 7, 9, 8, 1};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
    auto middle = [&](uint32_t a, uint32_t b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      m.positions.push_back(Normalize(m.positions[a] + m.positions[b]));
      return mid[key] = uint32_t(m.positions.size() - 1);
    };
    std::vector<uint32_t> next;
    for (size_t t = 0; t < m.indices.size(); t += 3) {
      const uint32_t a = m.indices[t], b = m.indices[t + 1], c = m.indices[t + 2];
      const uint32_t ab = middle(a, b), bc = middle(b, c), ca = middle(c, a);
      next.insert(next.end(), {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca});
    }
    m.indices = std::move(next);
  }
  for (size_t t = 0; t < m.indices.size(); t += 3) {  // make every face counter-clockwise outside
    const Vec3 a = m.positions[m.indices[t]], b = m.positions[m.indices[t + 1]], c = m.positions[m.indices[t + 2]];
    if (Dot(Cross(b - a, c - a), a + b + c) < 0) std::swap(m.indices[t + 1], m.indices[t + 2]);
  }
  m.normals = m.positions;
  return m;
}

// The light whose half vector with the viewer at infinity V is H: L = 2(H·V)H − V.
inline Vec3 LightForHalfVector(Vec3 H, Vec3 V) { return 2.0f * Dot(H, V) * H - V; }

// The icosphere scene: camera on +z, one light whose highlight peaks inside a face (H at
// the face's centroid direction) and one whose highlight peaks on an edge (H on the arc
// between two vertices, 30% of the way from the edge's middle to one end).
inline Scene IcosphereScene(int levels, int width = 640, int height = 480, float shininess = 64) {
  Scene s;
  s.width = width, s.height = height;
  s.camera = Camera{{0.3f, 0.4f, 3.4f}, {0, 0, 0}, {0, 1, 0}, 40, 0.1f, 20};
  s.ambient = {0.1f, 0.1f, 0.1f};
  s.background = {0.02f, 0.02f, 0.05f};
  Model sphere = MakeModel(Icosphere(levels), "icosphere");
  // Below saturation at the peaks, so that the peak values can be compared.
  sphere.material.ambient = sphere.material.diffuse = {0.45f, 0.22f, 0.15f};
  sphere.material.specular = {0.45f, 0.45f, 0.45f};
  sphere.material.shininess = shininess;
  const Mesh& mesh = sphere.mesh;
  const Vec3 V = Normalize(s.camera->eye - s.camera->target);
  // The faces nearest two directions left-up and right-down of the view direction.
  auto nearestFace = [&](Vec3 d) {
    size_t best = 0;
    float bestDot = -2;
    for (size_t t = 0; t < mesh.indices.size(); t += 3) {
      const Vec3 c = Normalize(mesh.positions[mesh.indices[t]] + mesh.positions[mesh.indices[t + 1]] +
                               mesh.positions[mesh.indices[t + 2]]);
      if (Dot(c, d) > bestDot) bestDot = Dot(c, d), best = t;
    }
    return best;
  };
  const size_t f1 = nearestFace(Normalize(V + Vec3{-0.45f, 0.3f, 0}));
  const Vec3 H1 = Normalize(mesh.positions[mesh.indices[f1]] + mesh.positions[mesh.indices[f1 + 1]] +
                            mesh.positions[mesh.indices[f1 + 2]]);
  const size_t f2 = nearestFace(Normalize(V + Vec3{0.4f, -0.3f, 0}));
  const Vec3 a = mesh.positions[mesh.indices[f2]], b = mesh.positions[mesh.indices[f2 + 1]];
  const Vec3 H2 = Normalize(0.8f * a + 1.2f * b);  // on the arc from a to b, past its middle
  s.lights = {{LightForHalfVector(H1, V), {0.7f, 0.7f, 0.7f}}, {LightForHalfVector(H2, V), {0.55f, 0.55f, 0.5f}}};
  s.models = {std::move(sphere)};
  s.shading.model = ShadingModel::kGouraud;
  return s;
}

inline std::string BunnyPath() { return std::string(FASTSHADE_SOURCE_DIR) + "/bench/models/bunny.obj"; }

// The bunny (bench/models/bunny.obj, 3674 faces) with the automatic camera and light.
inline Scene BunnyScene(int width = 640, int height = 480) {
  Scene s = SceneFromModel(BunnyPath());
  s.width = width, s.height = height;
  s.shading.model = ShadingModel::kGouraud;
  return s;
}

// The standard scenes (StandardScenes of test_scenes.h: teapot, sphere on a plane, bunny
// and their variants with other exponents) and the sphere on a plane two-sided, all at
// width x height (0: as they are), with their own model and method (phong exact).
inline std::vector<std::pair<std::string, Scene>> AdaptiveStandardScenes(int width = 0, int height = 0,
                                                                        bool exponentVariants = true) {
  std::vector<std::pair<std::string, Scene>> out;
  for (auto& [name, scene] : StandardScenes()) {
    if (!exponentVariants && name.find("n=") != std::string::npos) continue;
    out.push_back({name, scene});
    if (name == "sphere-on-plane") {
      Scene twoSided = scene;
      twoSided.two_sided = true, twoSided.cull = CullMode::kNone;
      out.push_back({"sphere-on-plane two-sided", twoSided});
    }
  }
  if (width > 0)
    for (auto& [name, scene] : out) scene.width = width, scene.height = height;
  return out;
}

// The pixels where exact Phong's specular term adds at least 8 levels to some channel: where
// the highlights are.
inline std::vector<bool> HighlightRegion(const Scene& scene) {
  Scene phong = scene;
  phong.shading.model = ShadingModel::kPhong;
  phong.shading.method = "exact";
  phong.shading.adaptive = false;
  const Image full = Render(phong, {.threads = 2});
  for (Model& m : phong.models) m.material.specular = {0, 0, 0};
  const Image diffuse = Render(phong, {.threads = 2});
  std::vector<bool> region(size_t(scene.width) * scene.height);
  for (size_t p = 0; p < region.size(); ++p)
    for (int k = 0; k < 3; ++k)
      if (int(full.rgb[p * 3 + k]) - int(diffuse.rgb[p * 3 + k]) >= 8) region[p] = true;
  return region;
}

// The error of an image against exact Phong in a region (HighlightRegion).
struct RegionError {
  int pixels = 0;
  double rms = 0;    // levels, all channels
  int maxError = 0;  // levels
  int peak = 0;      // brightest channel value in the region
};

inline RegionError ErrorIn(const Image& img, const Image& phong, const std::vector<bool>& region) {
  RegionError e;
  double se = 0;
  for (size_t p = 0; p < region.size(); ++p) {
    if (!region[p]) continue;
    ++e.pixels;
    for (int k = 0; k < 3; ++k) {
      const int d = int(img.rgb[p * 3 + k]) - int(phong.rgb[p * 3 + k]);
      se += double(d) * d;
      e.maxError = std::max(e.maxError, std::abs(d));
      e.peak = std::max(e.peak, int(img.rgb[p * 3 + k]));
    }
  }
  e.rms = e.pixels ? std::sqrt(se / (3.0 * e.pixels)) : 0;
  return e;
}

}  // namespace fastshade::scenes
