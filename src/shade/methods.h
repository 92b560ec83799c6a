// The registry of shading methods: one entry per method of every shading model, the only
// place a method is listed. Parsing (`--method`, the scene's "shading.method"), `--method
// all`, the tile workers' dispatch, `fastshade bench`, `fastshade methods` (the table in
// docs/scene-format.md) and the tests iterate it.
//
// An entry's kernels are found by its id, not stored in it, because the SIMD kernels exist
// once per compiled Highway target:
//   TileKernel<id>           the SIMD tile kernel, in the method's -inl.h (per target);
//   TileKernelReference<id>  its portable scalar reference (src/shade/reference/).
// The dispatch tables (src/render/tile_worker.cc, src/shade/reference/tile_reference.cc)
// are built from every id of this list, so an entry without kernels does not compile.
// Adding a method: an id below, its entry in kMethods, its two kernels (docs/ARCHITECTURE.md,
// "Adding a method").
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "fastshade/scene.h"

namespace fastshade::shade {

// Every shading method, in registry order: grouped by shading model, each model's
// default first.
enum class Method : uint8_t {
  kFace,  // flat
  kGouraudReference,
  kIncrements,
  kEvenOdd,
  kLanes,
  kSierpinski,
  kHighlight,
  kPhongExact,
  kFastRsqrt,
  kAdaptiveNormalize,
  kSlerp,
  kHybrid,
};
inline constexpr int kNumMethods = 12;

// How far a method's image may lie from its shading model's default method (its
// reference), per channel in 8-bit levels, with the exact specular power
// (`--specular exact`: an evaluator adds its own tolerance, docs/SPECULAR.md).
enum class ErrorBoundKind : uint8_t {
  kReference,  // the model's reference itself
  kLevels,     // at most `levels` levels, whatever the frame's tolerance
  kTolerance,  // at most ceil(255 · ShadingOptions::tolerance) levels: the method spends the tolerance
  kNone,       // no bound against the reference: the method changes the picture on purpose (`note`)
};
struct ErrorBound {
  ErrorBoundKind kind = ErrorBoundKind::kReference;
  int levels = 0;
  // The bound for a frame of the given tolerance (ShadingOptions::tolerance); -1 for kNone.
  constexpr int LevelsAt(float tolerance) const {
    switch (kind) {
      case ErrorBoundKind::kReference:
        return 0;
      case ErrorBoundKind::kLevels:
        return levels;
      case ErrorBoundKind::kTolerance: {
        const float scaled = 255.0f * tolerance - 1e-3f;  // ceil, robust to 1/255 · 255 = 1.0000001
        const int whole = int(scaled);
        return scaled > float(whole) ? whole + 1 : whole;
      }
      case ErrorBoundKind::kNone:
        return -1;
    }
    return -1;
  }
};

// What the triangle stage does with a method's triangles before they are set up.
enum class TriangleStage : uint8_t {
  kSetUp,              // set up as they are
  kSplitAtHighlights,  // split where Gouraud misses a highlight (shade/highlight_split.h)
};

// The specular evaluator of a frame whose scene names none (docs/SPECULAR.md).
enum class DefaultSpecular : uint8_t {
  kExactPow,  // t^n exactly: the methods that are references, or pay it per vertex or face
  kAuto,      // the cheapest evaluator within the specular tolerance: the accelerated Phong methods
};

struct MethodInfo {
  Method id;
  ShadingModel model;
  std::string_view name;          // `--method NAME`, "shading": {"method": NAME}
  std::string_view section = "";  // where METHODS.md describes it
  std::string_view summary;       // one line for tables and --help
  ErrorBound bound;
  std::string_view note;  // the error bound in words, and where it is derived and tested
  // Run instead when the frame interpolates perspective-correctly and this method steps
  // screen-linear values (itself when it handles perspective).
  Method perspectiveFallback;
  // Run instead of this method when the frame has more than maxLights lights (0: any
  // number, and manyLightsFallback is not used).
  int maxLights = 0;
  Method manyLightsFallback = Method::kFace;
  TriangleStage triangleStage = TriangleStage::kSetUp;
  DefaultSpecular specular = DefaultSpecular::kExactPow;
};

// Lights the blocked Phong methods keep per-light state for on the stack.
inline constexpr int kPhongMaxLights = 8;

// The two families whose entries share all but their names: Gouraud's fixed-point methods
// (the same integers as `increments`, so the same bound; perspective falls back to
// `reference`, whose float planes divide by 1/w) and Phong's blocked methods (they spend
// the frame's tolerance; per-light state on the stack; affine only).
constexpr MethodInfo FixedPointGouraud(Method id, std::string_view name, std::string_view section,
                                       std::string_view summary, std::string_view note) {
  return {.id = id,
          .model = ShadingModel::kGouraud,
          .name = name,
          .section = section,
          .summary = summary,
          .bound = {ErrorBoundKind::kLevels, 1},
          .note = note,
          .perspectiveFallback = Method::kGouraudReference};
}
constexpr MethodInfo BlockedPhong(Method id, std::string_view name, std::string_view section,
                                  std::string_view summary) {
  return {.id = id,
          .model = ShadingModel::kPhong,
          .name = name,
          .section = section,
          .summary = summary,
          .bound = {ErrorBoundKind::kTolerance},
          .note = "each block within 0.9 x tolerance of exact by its bound (docs/PHONG.md)",
          .perspectiveFallback = Method::kPhongExact,
          .maxLights = kPhongMaxLights,
          .manyLightsFallback = Method::kPhongExact,
          .specular = DefaultSpecular::kAuto};
}

inline constexpr MethodInfo kMethods[kNumMethods] = {
    {.id = Method::kFace,
     .model = ShadingModel::kFlat,
     .name = "face",
     .summary = "one colour per triangle, lit once with the face normal",
     .bound = {ErrorBoundKind::kReference},
     .note = "the reference of flat shading",
     .perspectiveFallback = Method::kFace},

    {.id = Method::kGouraudReference,
     .model = ShadingModel::kGouraud,
     .name = "reference",
     .section = "§1",
     .summary = "the intensity plane evaluated per pixel in float",
     .bound = {ErrorBoundKind::kReference},
     .note = "the reference of Gouraud shading",
     .perspectiveFallback = Method::kGouraudReference},
    FixedPointGouraud(Method::kIncrements, "increments", "§1", "fixed point, one serial add per pixel and channel",
                      "the exact plane in 20-bit fixed point, so within 1 level of reference (shade/gouraud_fixed.h)"),
    FixedPointGouraud(Method::kEvenOdd, "evenodd", "§3", "fixed point, two serial streams of even and odd pixels",
                      "the same integers as increments"),
    FixedPointGouraud(Method::kLanes, "lanes", "§3", "fixed point, one stream per SIMD lane",
                      "the same integers as increments"),
    FixedPointGouraud(Method::kSierpinski, "sierpinski", "§2",
                      "one traversal of a corner sub-triangle replayed onto four",
                      "the same integers as increments, replayed (raster/sierpinski.h)"),
    {.id = Method::kHighlight,
     .model = ShadingModel::kGouraud,
     .name = "highlight",
     .section = "§4",
     .summary = "triangles split where Gouraud misses a highlight, pieces shaded as reference",
     .bound = {ErrorBoundKind::kNone},
     .note = "keeps the highlights reference loses: the same pixels and depths, measured against exact Phong "
             "(docs/HIGHLIGHTS.md)",
     .perspectiveFallback = Method::kHighlight,
     .triangleStage = TriangleStage::kSplitAtHighlights},

    {.id = Method::kPhongExact,
     .model = ShadingModel::kPhong,
     .name = "exact",
     .summary = "the normal interpolated, normalized per pixel, Blinn-Phong with exact pow",
     .bound = {ErrorBoundKind::kReference},
     .note = "the reference of Phong shading",
     .perspectiveFallback = Method::kPhongExact},
    {.id = Method::kFastRsqrt,
     .model = ShadingModel::kPhong,
     .name = "fast-rsqrt",
     .summary = "exact with the hardware reciprocal square root and one Newton step",
     .bound = {ErrorBoundKind::kLevels, 1},
     .note = "normal relative error <= 2e-7 on x86 targets, so within 1 level of exact (docs/PHONG.md)",
     .perspectiveFallback = Method::kFastRsqrt,
     .specular = DefaultSpecular::kAuto},
    BlockedPhong(Method::kAdaptiveNormalize, "adaptive-normalize", "§7",
                 "unit normals at block ends, linear and unnormalized in between"),
    BlockedPhong(Method::kSlerp, "slerp", "§8", "N.L and N.H by the cosine recurrence along the great arc"),
    BlockedPhong(Method::kHybrid, "hybrid", "§6", "the full model at block ends, the intensity linear between"),
};

// The registry is indexed by id.
constexpr bool RegistryInIdOrder() {
  for (int i = 0; i < kNumMethods; ++i)
    if (int(kMethods[i].id) != i) return false;
  return true;
}
static_assert(RegistryInIdOrder(), "kMethods[i].id must be Method(i)");

constexpr const MethodInfo& Info(Method m) { return kMethods[int(m)]; }

// The shading models with their names (`--shading`, "shading.model").
struct ShadingModelInfo {
  ShadingModel model;
  std::string_view name;
};
inline constexpr ShadingModelInfo kShadingModels[] = {
    {ShadingModel::kFlat, "flat"}, {ShadingModel::kGouraud, "gouraud"}, {ShadingModel::kPhong, "phong"}};

// The entries of one shading model, in registry order: its default first.
std::span<const MethodInfo> MethodsOf(ShadingModel model);
// The model's default method: its reference.
Method DefaultMethod(ShadingModel model);
// The method called `name` of `model`, if it has one.
std::optional<Method> FindMethod(ShadingModel model, std::string_view name);
// The method a frame runs for `requested`, after the registry's fallbacks.
Method ResolveMethod(Method requested, bool perspectiveCorrect, int numLights);

}  // namespace fastshade::shade
