// fastshade bench: frame time of a scene, rendered repeatedly after a warm-up.
#include <nlohmann/json.hpp>
#include <tbb/task_arena.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "cli.h"
#include "hwy/targets.h"
#include "shade/gouraud_fixed.h"
#include "shade/methods.h"
#include "shade/phong_blocks.h"

namespace fastshade::cli {
namespace {

// One timed configuration of `--method all`: a method, and for the blocked Phong methods
// one of the tolerances asked for.
struct Variant {
  std::string method;
  float tolerance = 1.0f / 255.0f;
  bool tolerant = false;  // the tolerance applies (adaptive-normalize, slerp, hybrid)
  std::string Label() const {
    if (!tolerant) return method;
    char buf[64];
    std::snprintf(buf, sizeof buf, "%s@%g", method.c_str(), tolerance * 255.0f);
    return buf;
  }
};

double PsnrDb(const Image& a, const Image& b, int* maxDiff) {
  double se = 0;
  *maxDiff = 0;
  for (size_t i = 0; i < a.rgb.size(); ++i) {
    const int d = int(a.rgb[i]) - int(b.rgb[i]);
    se += double(d) * d;
    *maxDiff = std::max(*maxDiff, std::abs(d));
  }
  return se == 0 ? INFINITY : 10.0 * std::log10(255.0 * 255.0 * double(a.rgb.size()) / se);
}

// One JSON object per line. Invalid UTF-8 (a path in another encoding) becomes U+FFFD
// rather than failing the run after its work.
void PrintJsonLine(const nlohmann::ordered_json& line) {
  std::printf("%s\n",
              line.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace).c_str());
}

// A measurement to `decimals` places: the JSON shows no more digits than the timing has.
double Rounded(double value, int decimals) {
  const double scale = std::pow(10.0, decimals);
  return std::round(value * scale) / scale;
}

// A float as the double of its shortest decimal form: 1/255 as 0.003921569, not as the
// float's binary value 0.003921568859368563.
double Shortest(float value) {
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text - 1, value).ptr;
  *end = '\0';
  return std::strtod(text, nullptr);
}

// `--method all`: every method of the shading model (the blocked Phong methods at each of
// `tolerances`), at the given thread count or (with none given) at 1 thread and at all
// threads, frames taken round-robin over the variants so that a noisy machine slows all of
// them alike; speedups are against the first method of SupportedMethods at the same thread
// count (gouraud: reference; phong: exact, and also against fast-rsqrt), and each image is
// compared with the first method's (PSNR, max difference).
int RunBenchAllMethods(const SceneOverrides& overrides, int threads, int frames, int warmup, bool json,
                       bool scalarReference, const BenchAllOptions& all) {
  SceneOverrides base = overrides;
  base.method.clear();
  Scene scene = LoadSceneWithOverrides(base);
  const bool phong = scene.shading.model == ShadingModel::kPhong;
  std::vector<Variant> variants;
  for (const shade::MethodInfo& info : shade::MethodsOf(scene.shading.model)) {
    const std::string m(info.name);
    const bool tolerant = info.bound.kind == shade::ErrorBoundKind::kTolerance;
    if (!tolerant) {
      variants.push_back({m, scene.shading.tolerance, false});
      continue;
    }
    for (float t : all.tolerances) variants.push_back({m, t, true});
  }
  std::vector<int> threadCounts{threads};
  if (threads == 0) {
    threadCounts = {1};
    if (tbb::this_task_arena::max_concurrency() > 1) threadCounts.push_back(tbb::this_task_arena::max_concurrency());
  }
  const char* input = overrides.input.empty() ? "builtin" : overrides.input.c_str();
  const std::string target = scalarReference ? std::string("scalar-reference") : ActiveSimdTarget();
  if (!json)
    std::printf("%s: %dx%d, %s, SIMD %s, %d frames per method (median)\n"
                "| threads | method | ms/frame | min ms | Mpixels/s | speedup | %s PSNR | max diff | notes |\n"
                "|--------:|--------|---------:|-------:|----------:|--------:|%s------:|---------:|-------|\n",
                input, scene.width, scene.height, ToString(scene.shading.model), target.c_str(), frames,
                phong ? "vs fast-rsqrt | " : "", phong ? "--------------:|" : "");
  for (int t : threadCounts) {
    RenderOptions options;
    options.threads = t;
    options.scalar_reference = scalarReference;
    const size_t count = variants.size();
    std::vector<std::vector<double>> ms(count);
    std::vector<RenderStats> stats(count);
    std::vector<std::string> notes(count);
    std::vector<Image> images(count);
    auto configure = [&](size_t v) {
      scene.shading.method = variants[v].method;
      scene.shading.tolerance = variants[v].tolerance;
    };
    for (size_t v = 0; v < count; ++v) {
      configure(v);
      for (int i = 0; i < std::max(1, warmup); ++i) RenderInto(scene, &images[v], options, &stats[v]);
    }
    for (int f = 0; f < frames; ++f)
      for (size_t v = 0; v < count; ++v) {
        configure(v);
        shade::SierpinskiCounters& c = shade::GetSierpinskiCounters();
        c.Reset();
        shade::PhongCounters& pc = shade::GetPhongCounters();
        pc.Reset();
        const auto t0 = std::chrono::steady_clock::now();
        RenderInto(scene, &images[v], options, &stats[v]);
        ms[v].push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        if (f == 0 && c.triangles > 0) {
          char buf[200];
          std::snprintf(buf, sizeof buf, "%llu of %llu triangles fell back; %.1f%% of pixels replayed",
                        (unsigned long long)c.fallbacks.load(), (unsigned long long)c.triangles.load(),
                        100.0 * double(c.replayedPixels) / double(std::max<uint64_t>(1, c.replayedPixels + c.leftoverPixels)));
          notes[v] = buf;
        }
        if (f == 0 && stats[v].triangles_split > 0) {  // gouraud highlight (docs/HIGHLIGHTS.md)
          char buf[200];
          std::snprintf(buf, sizeof buf, "%llu triangles split into %llu pieces",
                        (unsigned long long)stats[v].triangles_split, (unsigned long long)stats[v].highlight_pieces);
          notes[v] = buf;
        }
        if (f == 0 && scene.shading.adaptive) {
          char buf[200];
          std::snprintf(buf, sizeof buf, "%s%sadaptive: %.1f%% of triangles took the full model", notes[v].c_str(),
                        notes[v].empty() ? "" : "; ",
                        100.0 * double(stats[v].triangles_full_model) / double(std::max<uint64_t>(1, stats[v].triangles_setup)));
          notes[v] = buf;
        }
        if (f == 0 && pc.cheapPixels + pc.exactPixels > 0) {
          char buf[200];
          const double spanPixels = double(pc.cheapPixels + pc.exactPixels);
          std::snprintf(buf, sizeof buf, "%.1f%% of span pixels from block ends; %.1f ends per 100 span pixels",
                        100.0 * double(pc.cheapPixels) / spanPixels, 100.0 * double(pc.ends) / spanPixels);
          notes[v] = buf;
        }
      }
    std::vector<double> medians(count), mpix(count), psnr(count);
    for (size_t v = 0; v < count; ++v) {
      std::sort(ms[v].begin(), ms[v].end());
      medians[v] = ms[v][ms[v].size() / 2];
      mpix[v] = double(stats[v].pixels_shaded) / (medians[v] * 1e3);
    }
    // fast-rsqrt: the baseline the accelerated Phong methods must beat.
    double rsqrtMedian = medians[0];
    for (size_t v = 0; v < count; ++v)
      if (variants[v].method == shade::Info(shade::Method::kFastRsqrt).name) rsqrtMedian = medians[v];
    for (size_t v = 0; v < count; ++v) {
      int maxDiff = 0;
      psnr[v] = PsnrDb(images[v], images[0], &maxDiff);
      const std::string label = variants[v].Label();
      char psnrText[32];
      std::snprintf(psnrText, sizeof psnrText, std::isfinite(psnr[v]) ? "%.2f" : "identical", psnr[v]);
      if (json) {
        PrintJsonLine({{"input", input},
                       {"width", scene.width},
                       {"height", scene.height},
                       {"shading", ToString(scene.shading.model)},
                       {"method", variants[v].method},
                       {"variant", label},
                       {"tolerance", Shortest(variants[v].tolerance)},
                       {"threads", t},
                       {"simd_target", target},
                       {"frames", frames},
                       {"median_ms", Rounded(medians[v], 4)},
                       {"min_ms", Rounded(ms[v].front(), 4)},
                       {"pixels_shaded", stats[v].pixels_shaded},
                       {"mpixels_per_s", Rounded(mpix[v], 3)},
                       {"speedup", Rounded(medians[0] / medians[v], 3)},
                       {"speedup_vs_fast_rsqrt", Rounded(rsqrtMedian / medians[v], 3)},
                       {"psnr_db", Rounded(std::isfinite(psnr[v]) ? psnr[v] : 999.0, 3)},
                       {"max_diff", maxDiff},
                       {"notes", notes[v]}});
      } else {
        char vsRsqrt[32] = "";
        if (phong) std::snprintf(vsRsqrt, sizeof vsRsqrt, "%.2fx | ", rsqrtMedian / medians[v]);
        std::printf("| %d | %s | %.2f | %.2f | %.1f | %.2fx | %s%s | %d | %s |\n", t, label.c_str(), medians[v],
                    ms[v].front(), mpix[v], medians[0] / medians[v], vsRsqrt, psnrText, maxDiff, notes[v].c_str());
      }
    }
  }
  return 0;
}

}  // namespace

void SelectSimdTarget(const std::string& name) {
  std::string known;
  for (int64_t target : hwy::SupportedAndGeneratedTargets()) {
    if (name == hwy::TargetName(target)) return hwy::SetSupportedTargetsForTest(target);
    known += std::string(known.empty() ? "" : ", ") + hwy::TargetName(target);
  }
  throw UsageError("--simd-target: '" + name + "' is not a target this binary and CPU run (" + known + ")");
}

int RunBench(const SceneOverrides& overrides, int threads, int frames, int warmup, bool json,
             bool scalarReference, const BenchAllOptions& all) {
  if (overrides.method == "all")
    return RunBenchAllMethods(overrides, threads, frames, warmup, json, scalarReference, all);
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
  // The method the scene names, or its model's default (the registry's first).
  const std::string methodName = scene.shading.method.empty()
                                     ? std::string(shade::Info(shade::DefaultMethod(scene.shading.model)).name)
                                     : scene.shading.method;
  const char* method = methodName.c_str();
  if (json) {
    PrintJsonLine({{"input", overrides.input.empty() ? "builtin" : overrides.input},
                   {"width", scene.width},
                   {"height", scene.height},
                   {"shading", ToString(scene.shading.model)},
                   {"method", method},
                   {"samples", FrameSamples(scene)},
                   {"threads", threadCount},
                   {"simd_target", target},
                   {"frames", frames},
                   {"median_ms", Rounded(median, 4)},
                   {"min_ms", Rounded(sorted.front(), 4)},
                   {"max_ms", Rounded(sorted.back(), 4)},
                   {"p10_ms", Rounded(quantile(0.1), 4)},
                   {"p90_ms", Rounded(quantile(0.9), 4)},
                   {"triangles", stats.triangles_in},
                   {"triangles_setup", stats.triangles_setup},
                   {"pixels_shaded", stats.pixels_shaded},
                   {"mpixels_per_s", Rounded(mpix, 3)},
                   {"mtriangles_per_s", Rounded(mtri, 3)},
                   {"adaptive", scene.shading.adaptive},
                   {"triangles_full_model", stats.triangles_full_model},
                   {"triangles_split", stats.triangles_split},
                   {"highlight_pieces", stats.highlight_pieces}});
  } else {
    std::printf("%s: %dx%d, %s/%s, %d sample%s, %d threads, SIMD %s\n",
                overrides.input.empty() ? "builtin" : overrides.input.c_str(), scene.width, scene.height,
                ToString(scene.shading.model), method, FrameSamples(scene), FrameSamples(scene) == 1 ? "" : "s",
                threadCount, target.c_str());
    std::printf("  %d frames: median %.3f ms (min %.3f, p10 %.3f, p90 %.3f, max %.3f)\n", frames, median,
                sorted.front(), quantile(0.1), quantile(0.9), sorted.back());
    std::printf("  %llu triangles (%llu set up), %llu pixels shaded: %.1f Mpixels/s, %.2f Mtriangles/s\n",
                static_cast<unsigned long long>(stats.triangles_in),
                static_cast<unsigned long long>(stats.triangles_setup),
                static_cast<unsigned long long>(stats.pixels_shaded), mpix, mtri);
    if (scene.shading.adaptive)  // METHODS.md §9, docs/HIGHLIGHTS.md
      std::printf("  adaptive: %llu of %llu triangles set up took the full model (%.1f%%)\n",
                  static_cast<unsigned long long>(stats.triangles_full_model),
                  static_cast<unsigned long long>(stats.triangles_setup),
                  100.0 * double(stats.triangles_full_model) / double(std::max<uint64_t>(1, stats.triangles_setup)));
    if (stats.triangles_split > 0)
      std::printf("  highlight: %llu triangles split into %llu pieces\n",
                  static_cast<unsigned long long>(stats.triangles_split),
                  static_cast<unsigned long long>(stats.highlight_pieces));
  }
  return 0;
}

}  // namespace fastshade::cli
