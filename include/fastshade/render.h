#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "fastshade/image.h"
#include "fastshade/scene.h"

namespace fastshade {

// Largest accepted image side, in pixels.
inline constexpr int kMaxImageSide = 16384;

struct RenderOptions {
  int threads = 0;  // 0: all cores. The output is the same bytes at any count.
  // Force the portable scalar reference kernels instead of the SIMD ones (tests, checks).
  bool scalar_reference = false;
};

struct RenderStats {
  uint64_t triangles_in = 0;      // triangles submitted
  uint64_t triangles_setup = 0;   // triangles that reached rasterization after clip/cull
  uint64_t pixels_shaded = 0;     // pixels that passed the depth test and were shaded
  // ShadingOptions::adaptive: triangles set up with the full model (a specular term kept:
  // phong and flat per triangle, gouraud when one of its vertices kept one).
  uint64_t triangles_full_model = 0;
  // Gouraud method "highlight": triangles split at their highlights, and the pieces drawn
  // in their place.
  uint64_t triangles_split = 0, highlight_pieces = 0;
  double ms_transform = 0, ms_setup = 0, ms_raster = 0, ms_total = 0;
};

// The one entry point: renders `scene` into an image of scene.width x scene.height.
// Throws Error for an invalid scene (size 0 or over kMaxImageSide, unknown method, ...).
Image Render(const Scene& scene, const RenderOptions& options = {}, RenderStats* stats = nullptr);
// The same into `image`, reusing its storage when the size is unchanged (no allocation
// per frame for a caller that renders repeatedly).
void RenderInto(const Scene& scene, Image* image, const RenderOptions& options = {},
                RenderStats* stats = nullptr);

// The camera matrices a frame uses (the scene's camera or the automatic one), for tools
// that must reproduce fastshade's projection exactly (the llvmpipe comparison).
struct FrameCamera {
  Camera camera;
  Mat4 viewFromWorld;
  Mat4 clipFromView;
  Vec3 toViewer;  // V = normalize(eye - target), the viewer at infinity
};
FrameCamera ComputeFrameCamera(const Scene& scene);

// Starts the worker threads LoadModel and Render share, and returns when they are
// started. Optional: the first parallel step of a process starts them otherwise, and
// waits for that on its own thread. A program that loads or renders soon after it
// starts can call this on a thread of its own first, so that the start overlaps its
// other work; `fastshade render` does.
void StartWorkerThreads();

// Name of the SIMD target the dispatcher picks on this machine (e.g. "AVX2").
std::string ActiveSimdTarget();

// Validates size, method and numbers of a scene; throws Error with a clear message.
void ValidateScene(const Scene& scene);

}  // namespace fastshade
