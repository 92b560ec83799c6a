// fastshade bench: frame time of a scene, rendered repeatedly after a warm-up.
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "cli.h"
#include "shade/gouraud_method.h"

namespace fastshade::cli {
namespace {

// `--method all`: every method of the shading model, at the given thread count or (with
// none given) at 1 thread and at all threads, frames taken round-robin over the methods so
// that a noisy machine slows all of them alike; speedups are against the first method of
// SupportedMethods at the same thread count (gouraud: reference).
int RunBenchAllMethods(const SceneOverrides& overrides, int threads, int frames, int warmup, bool json,
                       bool scalarReference) {
  SceneOverrides base = overrides;
  base.method.clear();
  Scene scene = LoadSceneWithOverrides(base);
  const std::vector<std::string> methods = SupportedMethods(scene.shading.model);
  std::vector<int> threadCounts{threads};
  if (threads == 0) {
    threadCounts = {1};
    if (tbb::this_task_arena::max_concurrency() > 1) threadCounts.push_back(tbb::this_task_arena::max_concurrency());
  }
  const char* input = overrides.input.empty() ? "builtin" : overrides.input.c_str();
  const std::string target = scalarReference ? std::string("scalar-reference") : ActiveSimdTarget();
  if (!json)
    std::printf("%s: %dx%d, %s, SIMD %s, %d frames per method (median)\n"
                "| threads | method | ms/frame | min ms | Mpixels/s | speedup | speedup (min) | notes |\n"
                "|--------:|--------|---------:|-------:|----------:|--------:|--------------:|-------|\n",
                input, scene.width, scene.height, ToString(scene.shading.model), target.c_str(), frames);
  for (int t : threadCounts) {
    RenderOptions options;
    options.threads = t;
    options.scalar_reference = scalarReference;
    std::vector<std::vector<double>> ms(methods.size());
    std::vector<RenderStats> stats(methods.size());
    std::vector<std::string> notes(methods.size());
    Image image;
    for (size_t m = 0; m < methods.size(); ++m) {
      scene.shading.method = methods[m];
      for (int i = 0; i < warmup; ++i) RenderInto(scene, &image, options, &stats[m]);
    }
    for (int f = 0; f < frames; ++f)
      for (size_t m = 0; m < methods.size(); ++m) {
        scene.shading.method = methods[m];
        shade::SierpinskiCounters& c = shade::GetSierpinskiCounters();
        c.Reset();
        const auto t0 = std::chrono::steady_clock::now();
        RenderInto(scene, &image, options, &stats[m]);
        ms[m].push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        if (f == 0 && c.triangles > 0) {
          char buf[200];
          std::snprintf(buf, sizeof buf, "%llu of %llu triangles fell back; %.1f%% of pixels replayed",
                        (unsigned long long)c.fallbacks.load(), (unsigned long long)c.triangles.load(),
                        100.0 * double(c.replayedPixels) / double(std::max<uint64_t>(1, c.replayedPixels + c.leftoverPixels)));
          notes[m] = buf;
        }
      }
    double baseMedian = 0, baseMin = 0;
    for (size_t m = 0; m < methods.size(); ++m) {
      std::sort(ms[m].begin(), ms[m].end());
      const double median = ms[m][ms[m].size() / 2];
      if (m == 0) baseMedian = median, baseMin = ms[m].front();
      const double mpix = double(stats[m].pixels_shaded) / (median * 1e3);
      if (json) {
        std::printf("{\"input\":\"%s\",\"width\":%d,\"height\":%d,\"shading\":\"%s\",\"method\":\"%s\","
                    "\"threads\":%d,\"simd_target\":\"%s\",\"frames\":%d,\"median_ms\":%.4f,\"min_ms\":%.4f,"
                    "\"pixels_shaded\":%llu,\"mpixels_per_s\":%.3f,\"speedup\":%.3f,\"speedup_min\":%.3f,\"notes\":\"%s\"}\n",
                    input, scene.width, scene.height, ToString(scene.shading.model), methods[m].c_str(), t,
                    target.c_str(), frames, median, ms[m].front(), (unsigned long long)stats[m].pixels_shaded, mpix,
                    baseMedian / median, baseMin / ms[m].front(), notes[m].c_str());
      } else {
        std::printf("| %d | %s | %.2f | %.2f | %.1f | %.2fx | %.2fx | %s |\n", t, methods[m].c_str(), median,
                    ms[m].front(), mpix, baseMedian / median, baseMin / ms[m].front(), notes[m].c_str());
      }
    }
  }
  return 0;
}

}  // namespace

int RunBench(const SceneOverrides& overrides, int threads, int frames, int warmup, bool json,
             bool scalarReference) {
  if (overrides.method == "all") return RunBenchAllMethods(overrides, threads, frames, warmup, json, scalarReference);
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
  const int cores = tbb::this_task_arena::max_concurrency();
  const int threadCount = threads > 0 ? std::min(threads, cores) : cores;  // as Render clamps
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
