// fastshade bench: frame time of a scene, rendered repeatedly after a warm-up.
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "cli.h"

namespace fastshade::cli {

int RunBench(const SceneOverrides& overrides, int threads, int frames, int warmup, bool json,
             bool scalarReference) {
  const Scene scene = LoadSceneWithOverrides(overrides);
  RenderOptions options;
  options.threads = threads;
  options.scalar_reference = scalarReference;
  RenderStats stats;
  Image image;
  for (int i = 0; i < warmup; ++i) RenderInto(scene, &image, options, &stats);
  std::vector<double> ms;
  for (int i = 0; i < frames; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    RenderInto(scene, &image, options, &stats);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::vector<double> sorted = ms;
  std::sort(sorted.begin(), sorted.end());
  auto quantile = [&](double q) { return sorted[size_t(q * double(sorted.size() - 1) + 0.5)]; };
  const double median = quantile(0.5);
  const int threadCount = threads > 0 ? threads : tbb::this_task_arena::max_concurrency();
  const double mpix = double(stats.pixels_shaded) / (median * 1e3);
  const double mtri = double(stats.triangles_in) / (median * 1e3);
  const std::string target = scalarReference ? std::string("scalar-reference") : ActiveSimdTarget();
  const char* method = scene.shading.method.empty() ? SupportedMethods(scene.shading.model)[0].c_str()
                                                    : scene.shading.method.c_str();
  if (json) {
    std::printf(
        "{\"input\":\"%s\",\"width\":%d,\"height\":%d,\"shading\":\"%s\",\"method\":\"%s\",\"threads\":%d,"
        "\"simd_target\":\"%s\",\"frames\":%d,\"median_ms\":%.4f,\"min_ms\":%.4f,\"max_ms\":%.4f,"
        "\"p10_ms\":%.4f,\"p90_ms\":%.4f,\"triangles\":%llu,\"triangles_setup\":%llu,\"pixels_shaded\":%llu,"
        "\"mpixels_per_s\":%.3f,\"mtriangles_per_s\":%.3f}\n",
        overrides.input.empty() ? "builtin" : overrides.input.c_str(), scene.width, scene.height,
        ToString(scene.shading.model), method, threadCount, target.c_str(), frames, median, sorted.front(),
        sorted.back(), quantile(0.1), quantile(0.9), static_cast<unsigned long long>(stats.triangles_in),
        static_cast<unsigned long long>(stats.triangles_setup), static_cast<unsigned long long>(stats.pixels_shaded),
        mpix, mtri);
  } else {
    std::printf("%s: %dx%d, %s/%s, %d threads, SIMD %s\n", overrides.input.empty() ? "builtin" : overrides.input.c_str(),
                scene.width, scene.height, ToString(scene.shading.model), method, threadCount, target.c_str());
    std::printf("  %d frames: median %.3f ms (min %.3f, p10 %.3f, p90 %.3f, max %.3f)\n", frames, median,
                sorted.front(), quantile(0.1), quantile(0.9), sorted.back());
    std::printf("  %llu triangles (%llu set up), %llu pixels shaded: %.1f Mpixels/s, %.2f Mtriangles/s\n",
                static_cast<unsigned long long>(stats.triangles_in),
                static_cast<unsigned long long>(stats.triangles_setup),
                static_cast<unsigned long long>(stats.pixels_shaded), mpix, mtri);
  }
  return 0;
}

}  // namespace fastshade::cli
