// One frame: transform -> setup and binning -> tile workers -> framebuffer -> image.
#include "render/renderer.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include "fastshade/error.h"
#include "fastshade/render.h"
#include "geometry/transform.h"
#include "render/frame.h"
#include "render/frame_setup.h"

namespace fastshade {
namespace render {

Framebuffer::Framebuffer(int w, int h)
    : width(w), height(h), stride((w + kTileSize - 1) / kTileSize * kTileSize) {
  const size_t rows = size_t(h + kTileSize - 1) / kTileSize * kTileSize;
  color = hwy::AllocateAligned<uint32_t>(size_t(stride) * rows);
  depth = hwy::AllocateAligned<float>(size_t(stride) * rows);
  if (!color || !depth) throw Error("out of memory for a " + std::to_string(w) + "x" + std::to_string(h) + " framebuffer");
}

namespace {

using Clock = std::chrono::steady_clock;
double Ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

TileGrid MakeGrid(int width, int height) {
  return {(width + kTileSize - 1) / kTileSize, (height + kTileSize - 1) / kTileSize};
}

// The framebuffer of the last frame rendered on this thread, reused while the size stays
// the same: a fresh 1080p colour+depth buffer costs thousands of page faults per frame.
// Buffers over 4096x4096 are released after their frame, so a one-off huge render does
// not keep its memory.
std::unique_ptr<Framebuffer>& CachedFramebuffer() {
  thread_local std::unique_ptr<Framebuffer> cached;
  return cached;
}

Framebuffer& AcquireFramebuffer(int width, int height) {
  std::unique_ptr<Framebuffer>& cached = CachedFramebuffer();
  if (!cached || cached->width != width || cached->height != height) {
    cached.reset();
    cached = std::make_unique<Framebuffer>(width, height);
  }
  return *cached;
}

void ReleaseFramebufferIfLarge() {
  std::unique_ptr<Framebuffer>& cached = CachedFramebuffer();
  if (cached && int64_t(cached->width) * cached->height > int64_t(4096) * 4096) cached.reset();
}

int ThreadCount(int requested) {
  return requested > 0 ? requested : tbb::this_task_arena::max_concurrency();
}

// Runs the tile workers over every tile; returns the pixels shaded.
uint64_t ShadeTiles(const TileContext& ctx, bool scalarReference, Image* image) {
  std::vector<uint64_t> shaded(size_t(ctx.grid.Count()), 0);
  tbb::parallel_for(0, ctx.grid.Count(), [&](int tile) {
    shaded[tile] = scalarReference ? ShadeTileReference(ctx, tile) : ShadeTile(ctx, tile);
    if (!image) return;
    // Resolve the tile while it is in cache: RGBA8 words to the image's RGB bytes.
    const int tx = tile % ctx.grid.tilesX, ty = tile / ctx.grid.tilesX;
    const int x0 = tx * kTileSize, x1 = std::min(x0 + kTileSize, image->width);
    const int y0 = ty * kTileSize, y1 = std::min(y0 + kTileSize, image->height);
    for (int y = y0; y < y1; ++y) {
      const uint32_t* src = ctx.framebuffer->ColorRow(y);
      uint8_t* dst = image->Pixel(x0, y);
      for (int x = x0; x < x1; ++x, dst += 3) {
        const uint32_t c = src[x];
        dst[0] = uint8_t(c), dst[1] = uint8_t(c >> 8), dst[2] = uint8_t(c >> 16);
      }
    }
  });
  uint64_t total = 0;
  for (uint64_t n : shaded) total += n;
  return total;
}

}  // namespace

std::vector<uint32_t> CoverageCounts(const std::vector<raster::ScreenVertex>& verts, int width,
                                     int height, int threads, bool cullBack) {
  tbb::task_arena arena(ThreadCount(threads));
  std::vector<uint32_t> counts(size_t(width) * height);
  arena.execute([&] {
    const TileGrid grid = MakeGrid(width, height);
    std::vector<BinnedChunk> chunks = SetupAndBinScreenTriangles(verts, width, height, cullBack, grid);
    FrameShading shading;
    shading.coverageCount = true;
    Framebuffer fb(width, height);
    const TileContext ctx{&shading, chunks.data(), chunks.size(), grid, &fb};
    ShadeTiles(ctx, false, nullptr);
    for (int y = 0; y < height; ++y) std::copy_n(fb.ColorRow(y), width, &counts[size_t(y) * width]);
  });
  return counts;
}

}  // namespace render

void ValidateScene(const Scene& scene) {
  auto fail = [](const std::string& what) { throw Error("scene: " + what); };
  if (scene.width < 1 || scene.height < 1 || scene.width > kMaxImageSide || scene.height > kMaxImageSide)
    fail("image size " + std::to_string(scene.width) + "x" + std::to_string(scene.height) +
         " is out of range (1 to " + std::to_string(kMaxImageSide) + " per side)");
  const std::vector<std::string> methods = SupportedMethods(scene.shading.model);
  if (!scene.shading.method.empty() &&
      std::find(methods.begin(), methods.end(), scene.shading.method) == methods.end()) {
    std::string list;
    for (const std::string& m : methods) list += (list.empty() ? "" : ", ") + m;
    fail("unknown method '" + scene.shading.method + "' for " + ToString(scene.shading.model) +
         " shading (supported: " + list + ")");
  }
  auto finite3 = [](Vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); };
  if (!finite3(scene.background) || !finite3(scene.ambient)) fail("background and ambient must be finite");
  for (size_t i = 0; i < scene.lights.size(); ++i) {
    const DirectionalLight& l = scene.lights[i];
    if (!finite3(l.direction) || !finite3(l.color) || Dot(l.direction, l.direction) == 0.0f)
      fail("light " + std::to_string(i) + " needs a finite, non-zero direction and a finite colour");
  }
  if (scene.camera) {
    const Camera& c = *scene.camera;
    if (!finite3(c.eye) || !finite3(c.target) || !finite3(c.up) || Dot(c.eye - c.target, c.eye - c.target) == 0.0f)
      fail("camera eye and target must be finite and distinct");
    if (!(c.fov_y > 0.0f && c.fov_y < 180.0f)) fail("camera fov_y must be in (0, 180) degrees");
    if (!(c.near > 0.0f && c.far > c.near && std::isfinite(c.far))) fail("camera needs 0 < near < far");
  }
  for (const Model& model : scene.models) {
    ValidateMesh(model.mesh, model.source.empty() ? "model" : model.source);
    const Material& m = model.material;
    if (!finite3(m.ambient) || !finite3(m.diffuse) || !finite3(m.specular) ||
        !(m.shininess >= 0.0f && std::isfinite(m.shininess)))
      fail((model.source.empty() ? "model" : model.source) + ": material needs finite colours and shininess >= 0");
  }
}

Image Render(const Scene& scene, const RenderOptions& options, RenderStats* stats) {
  using namespace render;
  const auto t0 = Clock::now();
  ValidateScene(scene);
  const FrameCamera frame = ComputeFrameCamera(scene);
  const Mat4 clipFromWorld = frame.clipFromView * frame.viewFromWorld;

  FrameShading shading;
  shading.model = scene.shading.model;
  shading.method = scene.shading.method.empty() ? SupportedMethods(shading.model).front() : scene.shading.method;
  shading.perspectiveCorrect = scene.shading.perspective_correct;
  shading.background = shade::PackColor(scene.background);
  for (const DirectionalLight& l : scene.lights) {
    const Vec3 L = Normalize(l.direction);
    shading.lights.push_back({L, Normalize(L + frame.toViewer), l.color});
  }
  for (const Model& model : scene.models) {
    const Material& m = model.material;
    shading.materials.push_back({Mul(m.ambient, scene.ambient), m.diffuse, m.specular, m.shininess});
  }

  Image image(scene.width, scene.height);
  RenderStats local;
  tbb::task_arena arena(ThreadCount(options.threads));
  arena.execute([&] {
    std::vector<geometry::VertexStream> streams(scene.models.size());
    std::vector<ModelInput> inputs;
    for (size_t m = 0; m < scene.models.size(); ++m) {
      const Model& model = scene.models[m];
      const Mat4 worldFromObject = model.transform.WorldFromObject();
      const geometry::VertexLighting lighting{shading.model, scene.two_sided, &shading.materials[m],
                                              shading.lights.data(), int(shading.lights.size())};
      geometry::TransformVerts(model.mesh, clipFromWorld * worldFromObject, worldFromObject, lighting, &streams[m]);
      inputs.push_back({&model.mesh, &streams[m], uint16_t(m)});
    }
    const auto t1 = Clock::now();
    const TileGrid grid = MakeGrid(scene.width, scene.height);
    SetupStats setupStats;
    std::vector<BinnedChunk> chunks = SetupAndBinTriangles(inputs, shading, scene.width, scene.height,
                                                           scene.cull == CullMode::kBack, scene.two_sided,
                                                           grid, &setupStats);
    const auto t2 = Clock::now();
    Framebuffer& fb = AcquireFramebuffer(scene.width, scene.height);
    const TileContext ctx{&shading, chunks.data(), chunks.size(), grid, &fb};
    local.pixels_shaded = ShadeTiles(ctx, options.scalar_reference, &image);
    ReleaseFramebufferIfLarge();
    const auto t3 = Clock::now();
    local.triangles_in = setupStats.trianglesIn;
    local.triangles_setup = setupStats.trianglesSetup;
    local.ms_transform = Ms(t0, t1);
    local.ms_setup = Ms(t1, t2);
    local.ms_raster = Ms(t2, t3);
    local.ms_total = Ms(t0, t3);
  });
  if (stats) *stats = local;
  return image;
}

}  // namespace fastshade
