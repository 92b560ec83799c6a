// libFuzzer target: the whole render of a fuzzed mesh. The bytes choose the image size
// (small), shading model and method, culling, two-sided and perspective-correct
// lighting, material (shininess 0 to 10000), lights, an optional camera and the mesh:
// vertex positions and normals drawn from a table of hard values (0, -0, NaN, +-inf,
// +-FLT_MAX, denormals, values that land on or near the near plane and the eye) or raw
// float bits, and indices (degenerate, collinear and repeated ones come naturally).
//
// Oracles: Render either throws fastshade::Error (a scene it refuses: NaN positions, a
// zero light direction, ...) or returns an image of the right size; and the SIMD kernels
// and the scalar reference agree (bit-identical for flat and Gouraud, within one 8-bit
// level for Phong, as docs/ARCHITECTURE.md promises). UBSan (float-cast-overflow is in
// clang's -fsanitize=undefined) turns a NaN or out-of-range float reaching the 8-bit
// conversion of the scalar reference into a report.

#include <fuzzer/FuzzedDataProvider.h>

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "fastshade/error.h"
#include "fastshade/render.h"
#include "fastshade/scene.h"

namespace {

using namespace fastshade;

float HardFloat(FuzzedDataProvider& in) {
  static const float kTable[] = {
      0.0f, -0.0f, 1.0f, -1.0f, 0.5f, -0.5f, 2.0f, -2.0f, 3.0f, 0.05f, -0.05f, 0.0499f,
      100.0f, -100.0f, 1e-3f, 1e6f, -1e6f, 1e20f, -1e20f, 1e30f, 1e-20f, -1e-30f,
      FLT_MAX, -FLT_MAX, FLT_MIN, -FLT_MIN, 1e-45f /* smallest denormal */,
      std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(),
      std::numeric_limits<float>::quiet_NaN(), 65536.0f, 1.0f + FLT_EPSILON, 1.0f - FLT_EPSILON};
  constexpr int kCount = int(sizeof kTable / sizeof kTable[0]);
  const uint8_t kind = in.ConsumeIntegral<uint8_t>();
  if (kind < 160) return kTable[kind % kCount];
  if (kind < 224) return float(int8_t(in.ConsumeIntegral<uint8_t>())) / 16.0f;  // a small grid
  const uint32_t bits = in.ConsumeIntegral<uint32_t>();
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

Vec3 HardVec(FuzzedDataProvider& in) {
  const float x = HardFloat(in), y = HardFloat(in), z = HardFloat(in);
  return {x, y, z};
}

// Colours and the like: mostly in [0, 1], sometimes anything.
Vec3 Colour(FuzzedDataProvider& in) {
  if (in.ConsumeBool()) return HardVec(in);
  return {in.ConsumeIntegral<uint8_t>() / 255.0f, in.ConsumeIntegral<uint8_t>() / 255.0f,
          in.ConsumeIntegral<uint8_t>() / 255.0f};
}

struct Size {
  int w, h;
};

// FASTSHADE_FUZZ_DUMP=1 prints the scene an input decodes to (to turn a finding into a
// test), with floats as exact hex literals.
void Dump(const Scene& s) {
  auto v = [](Vec3 a) {
    std::fprintf(stderr, "{%a, %a, %a}", double(a.x), double(a.y), double(a.z));
  };
  std::fprintf(stderr, "size %dx%d model %s method %s persp %d cull %d two_sided %d\n", s.width, s.height,
               ToString(s.shading.model), s.shading.method.c_str(), s.shading.perspective_correct,
               s.cull == CullMode::kBack, s.two_sided);
  if (s.camera) {
    std::fprintf(stderr, "camera eye ");
    v(s.camera->eye);
    std::fprintf(stderr, " target ");
    v(s.camera->target);
    std::fprintf(stderr, " up ");
    v(s.camera->up);
    std::fprintf(stderr, " fov %a near %a far %a\n", double(s.camera->fov_y), double(s.camera->near),
                 double(s.camera->far));
  }
  for (const DirectionalLight& l : s.lights) {
    std::fprintf(stderr, "light ");
    v(l.direction);
    std::fprintf(stderr, "\n");
  }
  const Model& m = s.models[0];
  std::fprintf(stderr, "shininess %a scale %a rotate ", double(m.material.shininess), double(m.transform.scale.x));
  v(m.transform.rotate_deg);
  std::fprintf(stderr, " translate ");
  v(m.transform.translate);
  std::fprintf(stderr, "\n");
  for (size_t i = 0; i < m.mesh.positions.size(); ++i) {
    std::fprintf(stderr, "v%zu ", i);
    v(m.mesh.positions[i]);
    std::fprintf(stderr, " n ");
    v(m.mesh.normals[i]);
    std::fprintf(stderr, "\n");
  }
  for (size_t i = 0; i < m.mesh.indices.size(); i += 3)
    std::fprintf(stderr, "f %u %u %u\n", m.mesh.indices[i], m.mesh.indices[i + 1], m.mesh.indices[i + 2]);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider in(data, size);
  Scene scene;
  static const Size kSizes[] = {{64, 48}, {1, 1}, {7, 5}, {65, 49}, {3, 130}, {130, 3}, {64, 64}};
  const Size s = kSizes[in.ConsumeIntegralInRange<int>(0, int(std::size(kSizes)) - 1)];
  scene.width = s.w;
  scene.height = s.h;
  const ShadingModel models[] = {ShadingModel::kFlat, ShadingModel::kGouraud, ShadingModel::kPhong};
  scene.shading.model = models[in.ConsumeIntegralInRange<int>(0, 2)];
  const std::vector<std::string> methods = SupportedMethods(scene.shading.model);
  scene.shading.method = methods[in.ConsumeIntegralInRange<size_t>(0, methods.size() - 1)];
  scene.shading.perspective_correct = in.ConsumeBool();
  scene.cull = in.ConsumeBool() ? CullMode::kBack : CullMode::kNone;
  scene.two_sided = in.ConsumeBool();
  scene.background = Colour(in);
  scene.ambient = Colour(in);

  const uint8_t flags = in.ConsumeIntegral<uint8_t>();
  if (flags & 1) {
    Camera c;
    c.eye = HardVec(in);
    c.target = (flags & 2) ? HardVec(in) : Vec3{0, 0, 0};
    c.up = (flags & 4) ? HardVec(in) : Vec3{0, 1, 0};
    if (flags & 8) {
      c.fov_y = HardFloat(in);
      c.near = HardFloat(in);
      c.far = HardFloat(in);
    }
    scene.camera = c;
  }
  scene.lights.clear();
  const int numLights = in.ConsumeIntegralInRange<int>(0, 3);
  for (int i = 0; i < numLights; ++i) scene.lights.push_back({HardVec(in), Colour(in)});

  Model model;
  static const float kShininess[] = {0.0f, 1.0f, 0.5f, 64.0f, 1000.0f, 10000.0f};
  model.material.shininess = kShininess[in.ConsumeIntegralInRange<int>(0, 5)];
  if (flags & 16) {
    model.material.ambient = Colour(in);
    model.material.diffuse = Colour(in);
    model.material.specular = Colour(in);
  }
  if (flags & 32) {
    const float scale = HardFloat(in);
    model.transform.scale = {scale, scale, scale};
    model.transform.rotate_deg = HardVec(in);
    model.transform.translate = HardVec(in);
  }
  const int numVerts = in.ConsumeIntegralInRange<int>(1, 48);
  for (int i = 0; i < numVerts; ++i) {
    model.mesh.positions.push_back(HardVec(in));
    // Normals: a unit axis, zero, or anything the table gives (not normalized).
    const uint8_t n = in.ConsumeIntegral<uint8_t>();
    model.mesh.normals.push_back(n < 64   ? Vec3{0, 0, 1}
                                 : n < 96 ? Vec3{0, 0, 0}
                                 : n < 128 ? Vec3{0, 0, -1}
                                           : HardVec(in));
  }
  while (in.remaining_bytes() >= 3 && model.mesh.indices.size() < 3 * 64) {
    for (int k = 0; k < 3; ++k) model.mesh.indices.push_back(in.ConsumeIntegral<uint8_t>() % numVerts);
  }
  model.source = "fuzz";
  scene.models.push_back(std::move(model));

  static const bool dump = std::getenv("FASTSHADE_FUZZ_DUMP") != nullptr;
  if (dump) Dump(scene);

  RenderOptions simd, scalar;
  simd.threads = scalar.threads = 1;
  scalar.scalar_reference = true;
  Image a, b;
  try {
    a = Render(scene, simd);
  } catch (const Error& e) {
    const std::string what = e.what();
    if (what.empty() || what.find('\n') != std::string::npos) std::abort();
    return 0;
  }
  b = Render(scene, scalar);  // the same scene was accepted once: it must render again
  const size_t bytes = size_t(scene.width) * scene.height * 3;
  if (a.rgb.size() != bytes || b.rgb.size() != bytes) std::abort();
  // The promise holds for the methods docs/ARCHITECTURE.md names; others (accelerated
  // approximations) are only held to not crashing and the UBSan checks.
  const std::string& method = scene.shading.method;
  if (method != "face" && method != "reference" && method != "exact") return 0;
  const int tolerance = scene.shading.model == ShadingModel::kPhong ? 1 : 0;
  for (size_t i = 0; i < bytes; ++i) {
    if (std::abs(int(a.rgb[i]) - int(b.rgb[i])) > tolerance) {
      std::fprintf(stderr, "SIMD and scalar reference differ at pixel (%zu, %zu) channel %zu: %d vs %d\n",
                   (i / 3) % scene.width, (i / 3) / scene.width, i % 3, a.rgb[i], b.rgb[i]);
      std::abort();
    }
  }
  return 0;
}
