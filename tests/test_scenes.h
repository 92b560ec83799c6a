// Meshes and scenes built in code for the tests: analytic shapes with exact normals.
#pragma once

#include <cmath>
#include <numbers>

#include "fastshade/fastshade.h"

namespace fastshade::testing {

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

}  // namespace fastshade::testing
