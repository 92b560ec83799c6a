// One frame: transform -> setup and binning -> tile workers -> framebuffer -> image.
#include "render/renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <span>

#include "fastshade/error.h"
#include "fastshade/render.h"
#include "raster/samples.h"
#include "render/frame.h"
#include "render/triangle_stage.h"
#include "render/vertex_stage.h"
#include "shade/frame_shading.h"
#include "util/parallel.h"

namespace fastshade {
namespace render {

namespace {

using Clock = std::chrono::steady_clock;
double Ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

// More threads than cores are clamped to the cores (the image is the same either way).
int ThreadCount(int requested) {
  const int cores = parallel::MaxConcurrency();
  return requested > 0 ? std::min(requested, cores) : cores;
}

// What a frame allocates, kept per calling thread between frames.
struct FrameScratch {
  std::vector<VertexStream> streams;
  std::vector<raster::BinnedChunk> chunks;
  std::vector<uint16_t> sums;  // the samples' sums (SamplePass::sums)
  std::vector<uint8_t> blankPasses;
  std::unique_ptr<SetupArenas> arenas = std::make_unique<SetupArenas>();

  // A frame of more than 4M triangles gives its memory back rather than keep it.
  void ReleaseIfLarge() {
    if (arenas->CapacityRecords() > (size_t(4) << 20)) *this = FrameScratch();
  }
};

FrameScratch& CallerScratch() {
  thread_local FrameScratch scratch;
  return scratch;
}

// Runs the tile workers over every tile; returns the pixels shaded. Each worker thread
// shades into its own tile buffer, which stays in its cache from tile to tile.
uint64_t ShadeTiles(const TileContext& ctx, bool scalarReference) {
  std::vector<uint64_t> shaded(size_t(ctx.grid.Count()), 0);
  parallel::For(0, ctx.grid.Count(), [&](int tile) {
    thread_local std::unique_ptr<raster::TileBuffer> buffer = std::make_unique<raster::TileBuffer>();
    shaded[tile] = scalarReference ? ShadeTileReference(ctx, tile, buffer.get()) : ShadeTile(ctx, tile, buffer.get());
  });
  uint64_t total = 0;
  for (uint64_t n : shaded) total += n;
  return total;
}

}  // namespace

std::vector<uint32_t> CoverageCounts(const std::vector<raster::ScreenVertex>& verts, int width, int height, int threads,
                                     bool cullBack) {
  std::vector<uint32_t> counts;
  parallel::WithThreads(ThreadCount(threads), [&] {
    SetupArenas arenas;
    const std::vector<raster::BinnedChunk> chunks = SetupAndBinScreenTriangles(
        verts, cullBack ? CullMode::kBack : CullMode::kNone, raster::TileGrid::ForImage(width, height), &arenas);
    counts = CoverageCounts(chunks, width, height);
  });
  return counts;
}

std::vector<uint32_t> CoverageCounts(const std::vector<raster::BinnedChunk>& chunks, int width, int height) {
  std::vector<uint32_t> counts(size_t(width) * height);
  const TileContext ctx{nullptr, chunks.data(), chunks.size(), raster::TileGrid::ForImage(width, height),
                        FrameOutput{.counts = counts.data(), .pass = {}}};
  ShadeTiles(ctx, false);
  return counts;
}

}  // namespace render

int FrameSamples(const Scene& scene) { return scene.samples.value_or(1); }

void ValidateScene(const Scene& scene) {
  auto fail = [](const std::string& what) { throw Error("scene: " + what); };
  if (scene.width < 1 || scene.height < 1 || scene.width > kMaxImageSide || scene.height > kMaxImageSide)
    fail("image size " + std::to_string(scene.width) + "x" + std::to_string(scene.height) + " is out of range (1 to " +
         std::to_string(kMaxImageSide) + " per side)");
  const std::vector<std::string> methods = SupportedMethods(scene.shading.model);
  if (!scene.shading.method.empty() &&
      std::find(methods.begin(), methods.end(), scene.shading.method) == methods.end()) {
    std::string list;
    for (const std::string& m : methods) list += (list.empty() ? "" : ", ") + m;
    fail("unknown method '" + scene.shading.method + "' for " + ToString(scene.shading.model) +
         " shading (supported: " + list + ")");
  }
  if (!(scene.shading.tolerance > 0.0f && scene.shading.tolerance <= 1.0f))
    fail("shading tolerance must be in (0, 1], not " + std::to_string(scene.shading.tolerance));
  auto finite3 = [](Vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); };
  if (!finite3(scene.background) || !finite3(scene.ambient)) fail("background and ambient must be finite");
  for (size_t i = 0; i < scene.lights.size(); ++i) {
    const DirectionalLight& l = scene.lights[i];
    // A zero direction is an error, not a light to skip: it is a mistake in the scene, and
    // skipping it would render a plausible but wrong image. Tiny and huge directions are
    // fine (LightDirection normalizes them without under- or overflow).
    if (!finite3(l.direction) || !finite3(l.color))
      fail("light " + std::to_string(i) + " needs a finite direction and a finite colour");
    if (l.direction.x == 0.0f && l.direction.y == 0.0f && l.direction.z == 0.0f)
      fail("light " + std::to_string(i) + " has a zero direction (it must point from the surface toward the light)");
  }
  if (scene.camera) {
    const Camera& c = *scene.camera;
    if (!finite3(c.eye) || !finite3(c.target) || !finite3(c.up) || Dot(c.eye - c.target, c.eye - c.target) == 0.0f)
      fail("camera eye and target must be finite and distinct");
    if (!(c.fov_y > 0.0f && c.fov_y < 180.0f)) fail("camera fov_y must be in (0, 180) degrees");
    if (!(c.near > 0.0f && c.far > c.near && std::isfinite(c.far))) fail("camera needs 0 < near < far");
  }
  const AutoView& v = scene.view;
  if (!std::isfinite(v.azimuth_deg)) fail("view azimuth must be finite");
  if (!(v.elevation_deg >= -90.0f && v.elevation_deg <= 90.0f)) fail("view elevation must be in [-90, 90] degrees");
  if (raster::SamplePattern(FrameSamples(scene)).empty())
    fail("samples must be 1, 2, 4, 8 or 16, not " + std::to_string(FrameSamples(scene)));
  if (!(v.zoom > 0.0f && v.zoom <= kMaxZoom)) fail("view zoom must be in (0, " + std::to_string(int(kMaxZoom)) + "]");
  for (const Model& model : scene.models) {
    ValidateMesh(model.mesh, model.source.empty() ? "model" : model.source);
    if (const std::optional<Mat4>& m = model.transform.matrix) {
      bool finite = true;
      for (int i = 0; i < 16; ++i) finite = finite && std::isfinite((*m)(i / 4, i % 4));
      if (!finite || (*m)(3, 0) != 0 || (*m)(3, 1) != 0 || (*m)(3, 2) != 0 || (*m)(3, 3) != 1)
        fail((model.source.empty() ? "model" : model.source) +
             ": transform matrix must be finite with a last row of 0, 0, 0, 1 (an affine transform)");
    }
    const Material& m = model.material;
    if (!finite3(m.ambient) || !finite3(m.diffuse) || !finite3(m.specular) ||
        !(m.shininess >= 0.0f && std::isfinite(m.shininess)))
      fail((model.source.empty() ? "model" : model.source) + ": material needs finite colours and shininess >= 0");
  }
}

void StartWorkerThreads() { parallel::StartPool(); }

Image Render(const Scene& scene, const RenderOptions& options, RenderStats* stats) {
  Image image;
  RenderInto(scene, &image, options, stats);
  return image;
}

void RenderInto(const Scene& scene, Image* out, const RenderOptions& options, RenderStats* stats) {
  using namespace render;
  const auto t0 = Clock::now();
  ValidateScene(scene);
  const FrameCamera frame = ComputeFrameCamera(scene);
  const Mat4 clipFromWorld = frame.clipFromView * frame.viewFromWorld;

  const shade::FrameShading shading = shade::ResolveFrameShading(scene, frame.toViewer);

  // Every pixel is written by its tile: reuse the caller's storage without clearing it.
  out->width = scene.width;
  out->height = scene.height;
  out->rgb.resize(size_t(scene.width) * scene.height * 3);
  RenderStats local;
  parallel::WithThreads(ThreadCount(options.threads), [&] {
    const auto tStart = Clock::now();
    // Per-frame arrays live on in the calling thread's scratch and keep their capacity,
    // so rendering frame after frame (bench, animation) allocates nothing once warm.
    FrameScratch& scratch = CallerScratch();
    std::vector<VertexStream>& streams = scratch.streams;
    streams.resize(scene.models.size());
    std::vector<ModelInput> inputs;
    std::vector<VertexTransform> transforms;
    transforms.reserve(scene.models.size());  // inputs point into it
    for (size_t m = 0; m < scene.models.size(); ++m) {
      const Model& model = scene.models[m];
      const Mat4 worldFromObject = WorldFromModel(scene, model);
      const VertexLighting lighting{scene.shading.model,        scene.two_sided,
                                    &shading.materials[m],      shading.lights.data(),
                                    int(shading.lights.size()), shading.CutoffsOf(m),
                                    scene.ambient};
      transforms.emplace_back(clipFromWorld * worldFromObject, worldFromObject, lighting);
      const bool perCorner = TransformPerCorner(model.mesh);
      if (perCorner) {
        streams[m] = VertexStream();
      } else {
        TransformVerts(model.mesh, transforms.back(), &streams[m]);
      }
      inputs.push_back({&model.mesh, &transforms.back(), perCorner ? nullptr : &streams[m], uint16_t(m),
                        worldFromObject.Determinant3() < 0 ? Winding::kReversed : Winding::kAsStored});
    }
    const auto t1 = Clock::now();
    const raster::TileGrid grid = raster::TileGrid::ForImage(scene.width, scene.height);
    // One sample and an opaque background: the tiles go straight to the image. Otherwise
    // every sample's pass adds its tiles to the sums, and the last resolves them to the
    // image, tile by tile (SamplePass).
    const std::span<const raster::SampleOffset> pattern = raster::SamplePattern(FrameSamples(scene));
    const bool transparent = scene.background_mode == BackgroundMode::kTransparent;
    std::vector<uint16_t>& sums = scratch.sums;
    sums.resize(pattern.size() > 1 ? size_t(scene.width) * scene.height * 4 : 0);  // written before read
    std::vector<uint8_t>& blankPasses = scratch.blankPasses;
    blankPasses.assign(size_t(grid.Count()), 0);
    out->alpha.resize(transparent ? size_t(scene.width) * scene.height : 0);
    std::vector<raster::BinnedChunk>& chunks = scratch.chunks;
    double msSetup = 0, msRaster = 0;
    for (const raster::SampleOffset& sample : pattern) {
      const auto tPass = Clock::now();
      SetupStats setupStats;
      SetupAndBinTriangles(inputs, shading, {scene.cull, scene.two_sided, sample}, grid, scratch.arenas.get(), &chunks,
                           &setupStats);
      const auto tBinned = Clock::now();
      const SamplePass pass{sums.data(), blankPasses.data(), int(&sample - pattern.data()), int(pattern.size()),
                            transparent};
      const FrameOutput output{.rgb = out->rgb.data(), .alpha = transparent ? out->alpha.data() : nullptr, .pass = pass};
      local.pixels_shaded += ShadeTiles(TileContext{&shading, chunks.data(), chunks.size(), grid, output},
                                        options.scalar_reference);
      msSetup += Ms(tPass, tBinned);
      msRaster += Ms(tBinned, Clock::now());
      // The counts of the triangles are those of one pass (the first; every pass sees the
      // same triangles but for the few that its offset moves across a pixel centre).
      if (&sample == &pattern.front()) {
        local.triangles_in = setupStats.trianglesIn;
        local.triangles_setup = setupStats.trianglesSetup;
        local.triangles_full_model = setupStats.trianglesFullModel;
        local.triangles_split = setupStats.trianglesSplit;
        local.highlight_pieces = setupStats.highlightPieces;
      }
    }
    scratch.ReleaseIfLarge();
    const auto t3 = Clock::now();
    local.ms_transform = Ms(tStart, t1);
    local.ms_setup = msSetup;
    local.ms_raster = msRaster;
    local.ms_total = Ms(t0, t3);
  });
  if (stats) *stats = local;
}

}  // namespace fastshade
