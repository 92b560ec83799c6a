#include "render/triangle_stage.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "geometry/clip.h"
#include "raster/setup.h"
#include "shade/adaptive.h"
#include "shade/highlight_split.h"
#include "shade/lighting.h"
#include "util/fresh_memory.h"
#include "util/parallel.h"

namespace fastshade::render {
namespace {

using geometry::ClipVertex;
using raster::ScreenVertex;

// A clip vertex's attributes into its screen vertex: all six slots, not only the used
// ones: a fixed copy is a few vector moves, where a variable-length loop becomes a memcpy
// call per vertex (docs/PERFORMANCE.md). The unused slots are never read.
void CopyAttributes(const ClipVertex& v, ScreenVertex* s) {
  static_assert(sizeof(s->attr) <= sizeof(v.attr));
  std::memcpy(s->attr, v.attr, sizeof(s->attr));
}

// The viewport (OpenGL's, with row 0 at the top, NDC -> pixels, depth -> [0, 1]) and the
// frame's sample offset: the geometry moves by minus the offset, so that the pixel centres
// sample the picture at centre + offset.
struct Viewport {
  float width, height;
  float sampleX = 0, sampleY = 0;  // pixels
};

ScreenVertex ToScreen(const ClipVertex& v, const Viewport& viewport) {
  ScreenVertex s;
  s.invW = 1.0f / v.clip.w;
  s.x = (v.clip.x * s.invW * 0.5f + 0.5f) * viewport.width - viewport.sampleX;
  s.y = (0.5f - v.clip.y * s.invW * 0.5f) * viewport.height - viewport.sampleY;
  s.z = v.clip.z * s.invW * 0.5f + 0.5f;
  CopyAttributes(v, &s);
  return s;
}

bool Finite(const Vec4& c) {
  return std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z) && std::isfinite(c.w);
}

// What each shading model interpolates, and where two-sided lighting finds back faces.
struct AttributeLayout {
  int numAttrs = 0;  // per clip vertex
  raster::SetupOptions setup;
};

AttributeLayout MakeLayout(ShadingModel model, bool perspectiveCorrect, bool cullBack, bool twoSided) {
  AttributeLayout layout;
  layout.setup.cullBack = cullBack;
  switch (model) {
    case ShadingModel::kFlat:
      break;
    case ShadingModel::kGouraud:
      layout.numAttrs = twoSided ? 6 : 3;  // front colour, back colour
      layout.setup.numPlanes = 3;
      layout.setup.backOffset = twoSided ? 3 : -1;
      break;
    case ShadingModel::kPhong:
      layout.numAttrs = 3;  // world normal
      layout.setup.numPlanes = 3;
      layout.setup.negateBack = twoSided;
      break;
  }
  layout.setup.perspectiveCorrect = perspectiveCorrect && layout.setup.numPlanes > 0;
  return layout;
}

// The frame as every step of the stage sees it, resolved once per frame.
struct TriangleFrame {
  const shade::FrameShading& shading;
  AttributeLayout layout;
  geometry::ClipVolume volume;
  int width, height;
  Viewport viewport;
  bool twoSided;
  bool splitAtHighlights;  // the method's TriangleStage (METHODS.md §4)
  bool adaptive;           // METHODS.md §9
};

// Where a model's corners come from: the vertex stage's stream, or transformed here
// (TransformPerCorner).
enum class VertexSource : uint8_t { kStream, kPerCorner };

// One input triangle on its way through the stage.
struct Corners {
  ClipVertex clip[3];
  uint32_t outcode[3];
  ScreenVertex screen[geometry::kMaxClipVerts];
  Vec3 world[3], normal[3];  // flat: world positions; adaptive and the highlight split: unit normals
  Vec3 color[3];             // flat and phong on a mesh with colours: the corners' (Mesh::colors)
  uint8_t fullModel[3] = {0, 0, 0};
  uint32_t Outside() const { return outcode[0] | outcode[1] | outcode[2]; }
};

enum class Assembly : uint8_t {
  kDropped,  // not finite, wholly outside one clip plane, or culled (back-facing, degenerate)
  kInside,   // inside every plane: its screen positions are set
  kClipped,  // to be clipped
};

// A chunk's output and what it counts.
struct ChunkOutput {
  raster::BinnedChunk* chunk = nullptr;
  uint64_t setUp = 0;      // triangles kept
  uint64_t fullModel = 0;  // adaptive: triangles set up with the full model
  shade::HighlightCounters highlight;
};

// Step 1, assemble and cull: the corners' clip positions, the trivial rejects and, for a
// triangle inside every plane, setup's own cull (raster::SetupDropsByArea: the same guard
// band and snapped area as SetupTriangle), before any normal, lighting or attribute is
// computed: about half of a closed mesh, and most of the stage's work when every corner
// is transformed here.
template <VertexSource kSource>
Assembly AssembleAndCull(const TriangleFrame& frame, const ModelInput& model, const uint32_t idx[3], Corners* t) {
  bool finite = true;
  for (int i = 0; i < 3; ++i) {
    if constexpr (kSource == VertexSource::kPerCorner) {
      t->clip[i].clip = ClipPosition(*model.transform, model.mesh->positions[idx[i]]);
    } else {
      t->clip[i].clip = model.verts->clip[idx[i]];
    }
    finite = finite && Finite(t->clip[i].clip);
  }
  if (!finite) return Assembly::kDropped;
  for (int i = 0; i < 3; ++i) t->outcode[i] = geometry::OutCode(t->clip[i].clip, frame.volume);
  if (t->outcode[0] & t->outcode[1] & t->outcode[2]) return Assembly::kDropped;  // wholly outside one plane
  if (t->Outside() != 0) return Assembly::kClipped;
  // Unclipped: the screen positions now (their attributes are copied in by Emit).
  for (int i = 0; i < 3; ++i) t->screen[i] = ToScreen(t->clip[i], frame.viewport);
  return raster::SetupDropsByArea(t->screen, frame.layout.setup.cullBack) ? Assembly::kDropped : Assembly::kInside;
}

// Step 2, attributes: what the frame's shading model uses of each corner (flat: world
// positions; gouraud: front and back colours, and normals for adaptive shading and the
// highlight split; phong: normals), from the model's stream or computed here. The model
// and the source are template parameters, fixed for a run of a chunk's triangles, so that
// the copy has no branch on them per triangle.
template <ShadingModel kModel, VertexSource kSource>
void ResolveAttributes(const TriangleFrame& frame, const ModelInput& model, const uint32_t idx[3], Corners* t) {
  const bool needNormals = frame.adaptive || frame.splitAtHighlights;
  const std::vector<Vec3>& colors = model.mesh->colors;
  for (int i = 0; i < 3; ++i) {
    const uint32_t k = idx[i];
    float* attr = t->clip[i].attr;
    if (kModel != ShadingModel::kGouraud && !colors.empty()) t->color[i] = colors[k];
    if constexpr (kSource == VertexSource::kPerCorner) {
      const TransformedVertex v =
          ShadeVertex(*model.transform, model.mesh->positions[k],
                      kModel == ShadingModel::kFlat ? Vec3() : model.mesh->normals[k],
                      kModel == ShadingModel::kGouraud && !colors.empty() ? &colors[k] : nullptr);
      t->world[i] = v.world, t->normal[i] = v.normal, t->fullModel[i] = v.fullModel;
      if constexpr (kModel == ShadingModel::kGouraud) {
        attr[0] = v.colorFront.x, attr[1] = v.colorFront.y, attr[2] = v.colorFront.z;
        if (frame.twoSided) attr[3] = v.colorBack.x, attr[4] = v.colorBack.y, attr[5] = v.colorBack.z;
      } else if constexpr (kModel == ShadingModel::kPhong) {
        attr[0] = v.normal.x, attr[1] = v.normal.y, attr[2] = v.normal.z;
      }
    } else {
      const VertexStream& vs = *model.verts;
      if constexpr (kModel == ShadingModel::kFlat) {
        t->world[i] = vs.world[k];
      } else if constexpr (kModel == ShadingModel::kGouraud) {
        const Vec3 front = vs.colorFront[k];
        attr[0] = front.x, attr[1] = front.y, attr[2] = front.z;
        if (frame.twoSided) {
          const Vec3 back = vs.colorBack[k];
          attr[3] = back.x, attr[4] = back.y, attr[5] = back.z;
        }
        if (needNormals) {
          t->normal[i] = vs.normal[k];
          if (!vs.fullModel.empty()) t->fullModel[i] = vs.fullModel[k];
        }
      } else {
        t->normal[i] = vs.normal[k];
        attr[0] = t->normal[i].x, attr[1] = t->normal[i].y, attr[2] = t->normal[i].z;
      }
    }
  }
}

// Sets up one (clipped) triangle and appends it, with `flags` (raster::kTriangleColor) added
// to setup's. Returns whether it was kept.
bool SetUpAndAppend(const ScreenVertex v[3], const TriangleFrame& frame, uint16_t material, uint32_t frontColor,
                    uint32_t backColor, raster::BinnedChunk* chunk, uint16_t flags = 0) {
  raster::TriangleSetup tri;
  if (raster::SetupTriangle(v, frame.width, frame.height, frame.layout.setup, &tri) != raster::SetupResult::kOk)
    return false;
  tri.material = material;
  tri.flags |= flags;
  tri.flatColor = (tri.flags & raster::kBackFacing) ? backColor : frontColor;
  chunk->tris.push_back(tri);
  return true;
}

// Step 3, emit: flat lighting per input triangle, then set up (split at highlights,
// clipped into a fan) and appended to the chunk, and the adaptive decision for its pieces.
template <ShadingModel kModel>
void Emit(const TriangleFrame& frame, const ModelInput& model, Assembly assembly, Corners* t, ChunkOutput* out) {
  const shade::FrameShading& shading = frame.shading;
  // Flat: lit once per input triangle with its world-space face normal (CCW front),
  // before clipping, so every clipped piece gets the same colour.
  uint32_t frontColor = 0, backColor = 0;
  shade::AdaptiveTriangle adaptive;  // what adaptive shading decides by (MarkAdaptive)
  const bool colored = !model.mesh->colors.empty();
  // The face's mean colour (flat shading's diffuse coefficient, and Phong's: one colour a
  // triangle, raster::kTriangleColor).
  const Vec3 meanColor = colored ? (t->color[0] + t->color[1] + t->color[2]) * (1.0f / 3.0f) : Vec3();
  uint16_t flags = 0;
  if constexpr (kModel == ShadingModel::kPhong) {
    if (colored) {
      frontColor = backColor = shade::PackColor(meanColor);
      flags = raster::kTriangleColor;
    }
  }
  if constexpr (kModel == ShadingModel::kFlat) {
    const Vec3 n = Normalize(Cross(t->world[1] - t->world[0], t->world[2] - t->world[0]));
    const shade::FrameMaterial own =
        colored ? shade::WithColor(shading.materials[model.material], meanColor, shading.sceneAmbient)
                : shade::FrameMaterial{};
    const shade::FrameMaterial& mat = colored ? own : shading.materials[model.material];
    const int nl = int(shading.lights.size());
    const float* cut = shading.CutoffsOf(model.material);
    frontColor = shade::PackColor(shade::ShadeBlinnPhong(n, mat, shading.lights.data(), nl, cut));
    backColor =
        frame.twoSided ? shade::PackColor(shade::ShadeBlinnPhong(-n, mat, shading.lights.data(), nl, cut)) : frontColor;
    if (cut) {
      adaptive.faceFull[0] = shade::SpecularKept(n, shading.lights.data(), nl, cut);
      adaptive.faceFull[1] =
          frame.twoSided ? shade::SpecularKept(-n, shading.lights.data(), nl, cut) : adaptive.faceFull[0];
    }
  } else {
    if (frame.adaptive || frame.splitAtHighlights) {
      for (int i = 0; i < 3; ++i) {
        adaptive.normal[i] = t->normal[i];
        adaptive.vertexFull[i] = t->fullModel[i];
      }
    }
  }
  raster::BinnedChunk* chunk = out->chunk;
  const size_t firstPiece = chunk->tris.size();
  if (assembly == Assembly::kInside) {
    for (int i = 0; i < 3; ++i) CopyAttributes(t->clip[i], &t->screen[i]);
    // The highlight split relights its pieces' new corners with the material: a mesh with
    // vertex colours is drawn unsplit (plain Gouraud) instead of in the material's colour.
    if (kModel == ShadingModel::kGouraud && frame.splitAtHighlights && !colored) {
      out->setUp +=
          shade::EmitHighlightTriangle(t->screen, adaptive.normal, frame.width, frame.height, frame.layout.setup,
                                       model.material, shading, &chunk->tris, &out->highlight);
    } else {
      out->setUp += SetUpAndAppend(t->screen, frame, model.material, frontColor, backColor, chunk, flags);
    }
    if (frame.adaptive)
      out->fullModel += shade::MarkAdaptive(
          shading, adaptive, model.material, frame.twoSided, &chunk->tris, firstPiece,
          frame.splitAtHighlights ? shade::AdaptiveCount::kInputTriangle : shade::AdaptiveCount::kEachPiece);
    return;
  }
  // A clipped triangle is shaded unsplit by the highlight method (docs/HIGHLIGHTS.md).
  ClipVertex poly[geometry::kMaxClipVerts];
  const int n = geometry::ClipPolygon(t->clip, frame.layout.numAttrs, t->Outside(), frame.volume, poly);
  for (int i = 0; i < n; ++i) t->screen[i] = ToScreen(poly[i], frame.viewport);
  for (int i = 1; i + 1 < n; ++i) {
    const ScreenVertex fan[3] = {t->screen[0], t->screen[i], t->screen[i + 1]};
    out->setUp += SetUpAndAppend(fan, frame, model.material, frontColor, backColor, chunk, flags);
  }
  if (frame.adaptive)
    out->fullModel += shade::MarkAdaptive(shading, adaptive, model.material, frame.twoSided, &chunk->tris, firstPiece,
                                          shade::AdaptiveCount::kEachPiece);
}

// The triangles [begin, end) of one model, through the three steps.
template <ShadingModel kModel, VertexSource kSource>
void SetUpRun(const TriangleFrame& frame, const ModelInput& model, size_t begin, size_t end, ChunkOutput* out) {
  for (size_t tri = begin; tri < end; ++tri) {
    const uint32_t* stored = &model.mesh->indices[tri * 3];
    const uint32_t reversed[3] = {stored[0], stored[2], stored[1]};
    const uint32_t* idx = model.winding == Winding::kReversed ? reversed : stored;
    Corners t;
    const Assembly assembly = AssembleAndCull<kSource>(frame, model, idx, &t);
    if (assembly == Assembly::kDropped) continue;
    ResolveAttributes<kModel, kSource>(frame, model, idx, &t);
    Emit<kModel>(frame, model, assembly, &t, out);
  }
}

template <ShadingModel kModel>
void SetUpRunOfModel(const TriangleFrame& frame, const ModelInput& model, size_t begin, size_t end, ChunkOutput* out) {
  if (model.verts == nullptr) {
    SetUpRun<kModel, VertexSource::kPerCorner>(frame, model, begin, end, out);
  } else {
    SetUpRun<kModel, VertexSource::kStream>(frame, model, begin, end, out);
  }
}

// Room for the records of `total` input triangles set up by `threads` threads: an even
// share each and two chunks more, so an arena rarely grows. Only what is written is
// touched; the rest of the reservation is address space.
size_t ArenaRecords(size_t total, size_t threads) { return total / std::max<size_t>(threads, 1) + 2 * kChunkTriangles; }

}  // namespace

void SetupArenas::BeginFrame(size_t threads, size_t records) {
  std::lock_guard<std::mutex> lock(mutex_);
  while (arenas_.size() < std::max<size_t>(threads, 1)) arenas_.push_back(std::make_unique<raster::SetupArena>());
  free_.clear();
  for (const std::unique_ptr<raster::SetupArena>& arena : arenas_) {
    arena->records.clear();
    detail::ReserveFresh(arena->records, records);
    free_.push_back(arena.get());
  }
}

raster::SetupArena* SetupArenas::Acquire() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (free_.empty()) {  // more threads at once than BeginFrame was told: one more arena
    arenas_.push_back(std::make_unique<raster::SetupArena>());
    return arenas_.back().get();
  }
  raster::SetupArena* arena = free_.back();
  free_.pop_back();
  return arena;
}

void SetupArenas::Release(raster::SetupArena* arena) {
  std::lock_guard<std::mutex> lock(mutex_);
  free_.push_back(arena);
}

size_t SetupArenas::CapacityRecords() const {
  size_t records = 0;
  for (const std::unique_ptr<raster::SetupArena>& arena : arenas_) records += arena->records.capacity();
  return records;
}

void SetupAndBinTriangles(const std::vector<ModelInput>& models, const shade::FrameShading& shading,
                          const TriangleStageOptions& options, const raster::TileGrid& grid, SetupArenas* arenas,
                          std::vector<raster::BinnedChunk>* chunksOut, SetupStats* stats) {
  std::vector<size_t> firstTriangle(models.size() + 1, 0);
  for (size_t m = 0; m < models.size(); ++m) firstTriangle[m + 1] = firstTriangle[m] + models[m].mesh->TriangleCount();
  const size_t total = firstTriangle.back();
  const size_t numChunks = (total + kChunkTriangles - 1) / kChunkTriangles;
  std::vector<raster::BinnedChunk>& chunks = *chunksOut;
  chunks.resize(numChunks);
  const ShadingModel model = shading.Model();
  const TriangleFrame frame{
      shading,
      MakeLayout(model, shading.perspectiveCorrect, options.cull == CullMode::kBack, options.twoSided),
      geometry::MakeClipVolume(grid.width, grid.height),
      grid.width,
      grid.height,
      {float(grid.width), float(grid.height), float(options.sample.x) / 16.0f, float(options.sample.y) / 16.0f},
      options.twoSided,
      shade::Info(shading.method).triangleStage == shade::TriangleStage::kSplitAtHighlights,
      shading.adaptive};
  std::vector<ChunkOutput> outputs(numChunks);
  const size_t threads = size_t(parallel::MaxConcurrency());
  arenas->BeginFrame(threads, ArenaRecords(total, threads));
  parallel::For(size_t(0), numChunks, [&](size_t c) {
    ChunkOutput& out = outputs[c];
    out.chunk = &chunks[c];
    const size_t begin = c * kChunkTriangles, end = std::min(total, begin + kChunkTriangles);
    raster::SetupArena* arena = arenas->Acquire();
    out.chunk->tris.Start(arena);
    // The chunk's runs of one model each, the steps chosen once per run.
    size_t m = std::upper_bound(firstTriangle.begin(), firstTriangle.end(), begin) - firstTriangle.begin() - 1;
    for (size_t g = begin; g < end; ++m) {
      const size_t runEnd = std::min(end, firstTriangle[m + 1]);
      if (runEnd <= g) continue;  // a model without triangles
      const size_t first = g - firstTriangle[m], last = runEnd - firstTriangle[m];
      switch (model) {
        case ShadingModel::kFlat:
          SetUpRunOfModel<ShadingModel::kFlat>(frame, models[m], first, last, &out);
          break;
        case ShadingModel::kGouraud:
          SetUpRunOfModel<ShadingModel::kGouraud>(frame, models[m], first, last, &out);
          break;
        case ShadingModel::kPhong:
          SetUpRunOfModel<ShadingModel::kPhong>(frame, models[m], first, last, &out);
          break;
      }
      g = runEnd;
    }
    BinTriangles(grid, out.chunk);
    arenas->Release(arena);
  });
  if (stats) {
    stats->trianglesIn = total;
    for (const ChunkOutput& out : outputs) {
      stats->trianglesSetup += out.setUp;
      stats->trianglesFullModel += out.fullModel;
      stats->trianglesSplit += out.highlight.split;
      stats->highlightPieces += out.highlight.pieces;
    }
  }
}

std::vector<raster::BinnedChunk> SetupAndBinScreenTriangles(const std::vector<ScreenVertex>& verts, CullMode cull,
                                                            const raster::TileGrid& grid, SetupArenas* arenas) {
  const size_t total = verts.size() / 3;
  const size_t numChunks = (total + kChunkTriangles - 1) / kChunkTriangles;
  std::vector<raster::BinnedChunk> chunks(numChunks);
  const shade::FrameShading unused;
  const TriangleFrame frame{unused,
                            MakeLayout(ShadingModel::kFlat, false, cull == CullMode::kBack, false),
                            {},
                            grid.width,
                            grid.height,
                            {float(grid.width), float(grid.height)},
                            false,
                            false,
                            false};
  const size_t threads = size_t(parallel::MaxConcurrency());
  arenas->BeginFrame(threads, ArenaRecords(total, threads));
  parallel::For(size_t(0), numChunks, [&](size_t c) {
    const size_t begin = c * kChunkTriangles, end = std::min(total, begin + kChunkTriangles);
    raster::SetupArena* arena = arenas->Acquire();
    chunks[c].tris.Start(arena);
    for (size_t t = begin; t < end; ++t) SetUpAndAppend(&verts[t * 3], frame, 0, 0, 0, &chunks[c]);
    BinTriangles(grid, &chunks[c]);
    arenas->Release(arena);
  });
  return chunks;
}

}  // namespace fastshade::render
