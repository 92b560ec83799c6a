#include "render/frame_setup.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "geometry/clip.h"
#include "util/parallel.h"
#include "raster/setup.h"
#include "render/highlight_split.h"
#include "shade/lighting.h"
#include "util/fresh_memory.h"

namespace fastshade::render {
namespace {

using geometry::ClipVertex;
using raster::ScreenVertex;

// A clip vertex's attributes into its screen vertex: all six slots, not only the used
// ones: a fixed copy is a few vector moves, while the variable-length loop became a
// memcpy call per vertex, a third of this loop's time in a Gouraud frame of small
// triangles. The unused slots are never read.
void CopyAttributes(const ClipVertex& v, ScreenVertex* s) {
  static_assert(sizeof(s->attr) <= sizeof(v.attr));
  std::memcpy(s->attr, v.attr, sizeof(s->attr));
}

// Viewport transform (OpenGL's, with row 0 at the top): NDC -> pixels, depth -> [0, 1].
ScreenVertex ToScreen(const ClipVertex& v, float width, float height) {
  ScreenVertex s;
  s.invW = 1.0f / v.clip.w;
  s.x = (v.clip.x * s.invW * 0.5f + 0.5f) * width;
  s.y = (0.5f - v.clip.y * s.invW * 0.5f) * height;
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

AttributeLayout MakeLayout(const FrameShading& shading, bool cullBack, bool twoSided) {
  AttributeLayout layout;
  layout.setup.cullBack = cullBack;
  switch (shading.model) {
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
  layout.setup.perspectiveCorrect = shading.perspectiveCorrect && layout.setup.numPlanes > 0;
  return layout;
}

// Sets up one (clipped) triangle and appends it. Returns whether it was kept.
bool EmitTriangle(const ScreenVertex v[3], int width, int height, const raster::SetupOptions& options,
                  uint16_t material, uint32_t frontColor, uint32_t backColor, BinnedChunk* chunk) {
  raster::TriangleSetup tri;
  if (raster::SetupTriangle(v, width, height, options, &tri) != raster::SetupResult::kOk) return false;
  tri.material = material;
  tri.flatColor = (tri.flags & raster::kBackFacing) ? backColor : frontColor;
  chunk->tris.push_back(tri);
  return true;
}

// Room for the records of `total` input triangles set up by `threads` threads: an even
// share each and two chunks more, so an arena rarely grows. Only what is written is
// touched; the rest of the reservation is address space.
size_t ArenaRecords(size_t total, size_t threads) { return total / std::max<size_t>(threads, 1) + 2 * kChunkTriangles; }

}  // namespace

void SetupArenas::BeginFrame(size_t threads, size_t records) {
  std::lock_guard<std::mutex> lock(mutex_);
  while (arenas_.size() < std::max<size_t>(threads, 1)) arenas_.push_back(std::make_unique<SetupArena>());
  free_.clear();
  for (const std::unique_ptr<SetupArena>& arena : arenas_) {
    arena->records.clear();
    detail::ReserveFresh(arena->records, records);
    free_.push_back(arena.get());
  }
}

SetupArena* SetupArenas::Acquire() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (free_.empty()) {  // more threads at once than BeginFrame was told: one more arena
    arenas_.push_back(std::make_unique<SetupArena>());
    return arenas_.back().get();
  }
  SetupArena* arena = free_.back();
  free_.pop_back();
  return arena;
}

void SetupArenas::Release(SetupArena* arena) {
  std::lock_guard<std::mutex> lock(mutex_);
  free_.push_back(arena);
}

size_t SetupArenas::CapacityRecords() const {
  size_t records = 0;
  for (const std::unique_ptr<SetupArena>& arena : arenas_) records += arena->records.capacity();
  return records;
}

void SetupAndBinTriangles(const std::vector<ModelInput>& models, const FrameShading& shading,
                          int width, int height, bool cullBack, bool twoSided, const TileGrid& grid,
                          SetupArenas* arenas, std::vector<BinnedChunk>* chunksOut, SetupStats* stats) {
  std::vector<size_t> firstTriangle(models.size() + 1, 0);
  for (size_t m = 0; m < models.size(); ++m)
    firstTriangle[m + 1] = firstTriangle[m] + models[m].mesh->TriangleCount();
  const size_t total = firstTriangle.back();
  const size_t numChunks = (total + kChunkTriangles - 1) / kChunkTriangles;
  std::vector<BinnedChunk>& chunks = *chunksOut;
  chunks.resize(numChunks);
  std::vector<uint64_t> setupCounts(numChunks, 0);
  const AttributeLayout layout = MakeLayout(shading, cullBack, twoSided);
  const geometry::ClipVolume volume = geometry::MakeClipVolume(width, height);
  const float fw = float(width), fh = float(height);
  const bool flat = shading.model == ShadingModel::kFlat;
  // METHODS.md §4 and §9 (render/highlight_split.h): per input triangle, before clipping.
  const bool highlight = shading.model == ShadingModel::kGouraud && shading.gouraudMethod == shade::GouraudMethod::kHighlight;
  std::vector<HighlightCounters> highlightCounts(numChunks);

  const bool needNormals = !flat && (shading.adaptive || highlight);  // AdaptiveTriangle's normals
  const size_t threads = size_t(parallel::MaxConcurrency());
  arenas->BeginFrame(threads, ArenaRecords(total, threads));
  parallel::For(size_t(0), numChunks, [&](size_t c) {
    BinnedChunk& chunk = chunks[c];
    const size_t begin = c * kChunkTriangles, end = std::min(total, begin + kChunkTriangles);
    SetupArena* arena = arenas->Acquire();
    chunk.tris.Start(arena);
    size_t m = std::upper_bound(firstTriangle.begin(), firstTriangle.end(), begin) - firstTriangle.begin() - 1;
    for (size_t g = begin; g < end; ++g) {
      while (g >= firstTriangle[m + 1]) ++m;
      const ModelInput& model = models[m];
      const uint32_t* idx = &model.mesh->indices[(g - firstTriangle[m]) * 3];
      // The corners' vertex-stage output: from the model's stream, or computed here. Only
      // what the mode uses is copied (this loop is a fifth of a Gouraud frame).
      ClipVertex cv[3];
      Vec3 world[3], normal[3];  // flat; adaptive and highlight (normal)
      uint8_t fullModel[3] = {0, 0, 0};
      auto attributes = [&](int i, Vec3 front, Vec3 back, Vec3 n) {
        if (shading.model == ShadingModel::kGouraud) {
          cv[i].attr[0] = front.x, cv[i].attr[1] = front.y, cv[i].attr[2] = front.z;
          if (twoSided) cv[i].attr[3] = back.x, cv[i].attr[4] = back.y, cv[i].attr[5] = back.z;
        } else if (shading.model == ShadingModel::kPhong) {
          cv[i].attr[0] = n.x, cv[i].attr[1] = n.y, cv[i].attr[2] = n.z;
        }
      };
      // Positions first: a triangle that setup would cull or drop as degenerate is
      // skipped before its corners' normals, lighting and attributes (about half of a
      // closed mesh; with a vertex per corner that is most of this loop's work).
      bool finite = true;
      for (int i = 0; i < 3; ++i) {
        cv[i].clip = model.verts == nullptr ? ClipPosition(*model.transform, model.mesh->positions[idx[i]])
                                            : model.verts->clip[idx[i]];
        finite = finite && Finite(cv[i].clip);
      }
      if (!finite) continue;
      const uint32_t c0 = geometry::OutCode(cv[0].clip, volume), c1 = geometry::OutCode(cv[1].clip, volume),
                     c2 = geometry::OutCode(cv[2].clip, volume);
      if (c0 & c1 & c2) continue;  // wholly outside one plane
      // Unclipped: the screen positions now (their attributes are copied in below).
      ScreenVertex sv[geometry::kMaxClipVerts];
      if ((c0 | c1 | c2) == 0) {
        for (int i = 0; i < 3; ++i) sv[i] = ToScreen(cv[i], fw, fh);
        if (raster::SetupDropsByArea(sv, layout.setup.cullBack)) continue;
      }
      for (int i = 0; i < 3; ++i) {
        const uint32_t k = idx[i];
        if (model.verts == nullptr) {
          const TransformedVertex v = ShadeVertex(
              *model.transform, model.mesh->positions[k], flat ? Vec3() : model.mesh->normals[k]);
          world[i] = v.world, normal[i] = v.normal, fullModel[i] = v.fullModel;
          attributes(i, v.colorFront, v.colorBack, v.normal);
        } else {
          const VertexStream& vs = *model.verts;
          if (flat) {
            world[i] = vs.world[k];
          } else if (shading.model == ShadingModel::kGouraud) {
            attributes(i, vs.colorFront[k], twoSided ? vs.colorBack[k] : Vec3(), Vec3());
            if (needNormals) {
              normal[i] = vs.normal[k];
              if (!vs.fullModel.empty()) fullModel[i] = vs.fullModel[k];
            }
          } else {
            normal[i] = vs.normal[k];
            attributes(i, Vec3(), Vec3(), normal[i]);
          }
        }
      }

      // Flat: lit once per input triangle with its world-space face normal (CCW front),
      // before clipping, so every clipped piece gets the same colour.
      uint32_t frontColor = 0, backColor = 0;
      AdaptiveTriangle adaptive;  // what adaptive shading decides by (MarkAdaptive)
      if (flat) {
        const Vec3 p0 = world[0], p1 = world[1], p2 = world[2];
        const Vec3 n = Normalize(Cross(p1 - p0, p2 - p0));
        const shade::FrameMaterial& mat = shading.materials[model.material];
        const int nl = int(shading.lights.size());
        const float* cut = shading.adaptive ? shading.specularCutoff.data() + size_t(model.material) * nl : nullptr;
        frontColor = shade::PackColor(shade::ShadeBlinnPhong(n, mat, shading.lights.data(), nl, cut));
        backColor = twoSided ? shade::PackColor(shade::ShadeBlinnPhong(-n, mat, shading.lights.data(), nl, cut))
                             : frontColor;
        if (cut) {
          adaptive.faceFull[0] = shade::SpecularKept(n, shading.lights.data(), nl, cut);
          adaptive.faceFull[1] = twoSided ? shade::SpecularKept(-n, shading.lights.data(), nl, cut) : adaptive.faceFull[0];
        }
      } else if (shading.adaptive || highlight) {
        for (int i = 0; i < 3; ++i) {
          adaptive.normal[i] = normal[i];
          adaptive.vertexFull[i] = fullModel[i];
        }
      }
      const size_t firstPiece = chunk.tris.size();

      if ((c0 | c1 | c2) == 0) {
        for (int i = 0; i < 3; ++i) CopyAttributes(cv[i], &sv[i]);
        if (highlight)
          setupCounts[c] += EmitHighlightTriangle(sv, adaptive.normal, width, height, layout.setup, model.material,
                                                  shading, &chunk, &highlightCounts[c]);
        else
          setupCounts[c] += EmitTriangle(sv, width, height, layout.setup, model.material, frontColor, backColor, &chunk);
        if (shading.adaptive)
          MarkAdaptive(shading, adaptive, model.material, twoSided, &chunk, firstPiece, &highlightCounts[c], highlight);
        continue;
      }
      // A clipped triangle is shaded unsplit by the highlight method (docs/HIGHLIGHTS.md).
      ClipVertex poly[geometry::kMaxClipVerts];
      const int n = geometry::ClipPolygon(cv, layout.numAttrs, c0 | c1 | c2, volume, poly);
      for (int i = 0; i < n; ++i) sv[i] = ToScreen(poly[i], fw, fh);
      for (int i = 1; i + 1 < n; ++i) {
        const ScreenVertex fan[3] = {sv[0], sv[i], sv[i + 1]};
        setupCounts[c] += EmitTriangle(fan, width, height, layout.setup, model.material, frontColor, backColor, &chunk);
      }
      if (shading.adaptive) MarkAdaptive(shading, adaptive, model.material, twoSided, &chunk, firstPiece, &highlightCounts[c]);
    }
    BinTriangles(grid, &chunk);
    arenas->Release(arena);
  });
  if (stats) {
    stats->trianglesIn = total;
    for (uint64_t n : setupCounts) stats->trianglesSetup += n;
    for (const HighlightCounters& h : highlightCounts) {
      stats->trianglesFullModel += h.fullModel;
      stats->trianglesSplit += h.split;
      stats->highlightPieces += h.pieces;
    }
  }
}

std::vector<BinnedChunk> SetupAndBinScreenTriangles(const std::vector<ScreenVertex>& verts, int width,
                                                    int height, bool cullBack, const TileGrid& grid,
                                                    SetupArenas* arenas) {
  const size_t total = verts.size() / 3;
  const size_t numChunks = (total + kChunkTriangles - 1) / kChunkTriangles;
  std::vector<BinnedChunk> chunks(numChunks);
  raster::SetupOptions options;
  options.cullBack = cullBack;
  const size_t threads = size_t(parallel::MaxConcurrency());
  arenas->BeginFrame(threads, ArenaRecords(total, threads));
  parallel::For(size_t(0), numChunks, [&](size_t c) {
    const size_t begin = c * kChunkTriangles, end = std::min(total, begin + kChunkTriangles);
    SetupArena* arena = arenas->Acquire();
    chunks[c].tris.Start(arena);
    for (size_t t = begin; t < end; ++t) EmitTriangle(&verts[t * 3], width, height, options, 0, 0, 0, &chunks[c]);
    BinTriangles(grid, &chunks[c]);
    arenas->Release(arena);
  });
  return chunks;
}

}  // namespace fastshade::render
