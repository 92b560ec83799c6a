// The scene `fastshade render` draws when it is given no scene: the teapot on a ground plane.

#include <cstdint>
#include <utility>

#include "fastshade/io.h"

namespace fastshade {
namespace {

// A square in the plane y = 0 centred on the origin, split into cells x cells quads so
// that it has enough triangles to exercise binning, with normals +y and counter-clockwise
// winding seen from above.
Mesh BuildGroundMesh(float size, int cells) {
  Mesh mesh;
  const int n = cells + 1;
  for (int i = 0; i <= cells; ++i) {
    for (int j = 0; j <= cells; ++j) {
      const float x = size * (static_cast<float>(j) / cells - 0.5f);
      const float z = size * (static_cast<float>(i) / cells - 0.5f);
      mesh.positions.push_back({x, 0.0f, z});
      mesh.normals.push_back({0.0f, 1.0f, 0.0f});
    }
  }
  for (int i = 0; i < cells; ++i) {
    for (int j = 0; j < cells; ++j) {
      // a = (x_j, z_i), b = (x_j, z_i+1), c = (x_j+1, z_i+1), d = (x_j+1, z_i):
      // (b - a) x (c - a) = +z x +x = +y, so a, b, c and a, c, d face up.
      const uint32_t a = static_cast<uint32_t>(i * n + j);
      const uint32_t b = static_cast<uint32_t>((i + 1) * n + j);
      const uint32_t c = static_cast<uint32_t>((i + 1) * n + j + 1);
      const uint32_t d = static_cast<uint32_t>(i * n + j + 1);
      mesh.indices.insert(mesh.indices.end(), {a, b, c, a, c, d});
    }
  }
  return mesh;
}

}  // namespace

Scene BuiltinScene() {
  Scene scene;
  scene.width = 1280;
  scene.height = 720;

  Model teapot;
  teapot.mesh = BuildTeapotMesh(16);
  teapot.material.ambient = {0.75f, 0.25f, 0.2f};
  teapot.material.diffuse = {0.75f, 0.25f, 0.2f};
  teapot.material.specular = {0.6f, 0.6f, 0.6f};
  teapot.material.shininess = 64;
  teapot.source = "builtin:teapot";

  Model ground;
  ground.mesh = BuildGroundMesh(8.0f, 8);
  ground.material.ambient = {0.5f, 0.5f, 0.5f};
  ground.material.diffuse = {0.5f, 0.5f, 0.5f};
  ground.material.specular = {0.1f, 0.1f, 0.1f};
  ground.material.shininess = 16;
  ground.source = "builtin:ground";

  scene.models.push_back(std::move(teapot));
  scene.models.push_back(std::move(ground));

  // The teapot spans x in [-3, 3.43], y in [0, 3.15], z in [-2, 2]. The camera looks at
  // its middle from about 8.5 units away, 30 degrees round from the front towards the
  // spout and 25 degrees up, which fills about half the frame height with the teapot and
  // leaves the near part of the ground in view.
  Camera camera;
  camera.target = {0.2f, 1.3f, 0.0f};
  camera.eye = {4.05f, 4.9f, 6.67f};
  camera.up = {0.0f, 1.0f, 0.0f};
  camera.fov_y = 40;
  camera.near = 0.1f;
  camera.far = 100;
  scene.camera = camera;

  scene.ambient = {0.1f, 0.1f, 0.1f};
  // Key light from the upper left front and a dim cool fill from the right back, so that
  // the side away from the key is not flat black.
  scene.lights = {
      DirectionalLight{Normalize(Vec3{-0.4f, 0.8f, 0.6f}), {1.0f, 1.0f, 1.0f}},
      DirectionalLight{Normalize(Vec3{0.7f, 0.3f, -0.6f}), {0.2f, 0.22f, 0.25f}},
  };

  scene.shading.model = ShadingModel::kPhong;
  scene.shading.method = "exact";
  scene.cull = CullMode::kBack;
  scene.two_sided = false;
  return scene;
}

}  // namespace fastshade
