// Binning: each set-up triangle goes to the list of every tile its bounding box touches.
// A frame's triangles are set up in chunks of a fixed number of input triangles, each
// chunk binned on its own; a tile reads the chunks in order, so every pixel sees the
// triangles in submission order whatever the thread count.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "raster/setup.h"
#include "raster/span_walker.h"
#include "raster/tile.h"

namespace fastshade::raster {

// The setup records of the chunks one thread set up in a frame, back to back: one dense
// array, big enough for huge pages and reused from frame to frame, instead of a vector
// per chunk reserved for all its input triangles and filled to a fraction (whose memory
// would come in blocks too small for huge pages; docs/PERFORMANCE.md).
struct SetupArena {
  std::vector<TriangleSetup> records;
};

// A chunk's triangles: a run of one arena's records. While its chunk is set up the run
// is the arena's last, so push_back appends to both; once setup is done the arenas no
// longer grow and the run stays put. A list used on its own (never Start()ed: tests,
// the highlight coverage counts) keeps an arena of its own.
class SetupList {
 public:
  // Begins an empty run at the end of `arena`.
  void Start(SetupArena* arena) {
    owned_.reset();
    arena_ = arena;
    first_ = arena->records.size();
    size_ = 0;
  }
  void push_back(const TriangleSetup& tri) {
    if (arena_ == nullptr) Own();
    arena_->records.push_back(tri);  // the run is the arena's last (see Start)
    ++size_;
  }
  // Replaces the list with a copy of `tris`, in an arena of its own.
  void Assign(const std::vector<TriangleSetup>& tris) {
    Own();
    owned_->records = tris;
    size_ = tris.size();
  }
  size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  TriangleSetup* data() { return arena_ ? arena_->records.data() + first_ : nullptr; }
  const TriangleSetup* data() const { return arena_ ? arena_->records.data() + first_ : nullptr; }
  TriangleSetup& operator[](size_t i) { return data()[i]; }
  const TriangleSetup& operator[](size_t i) const { return data()[i]; }
  const TriangleSetup* begin() const { return data(); }
  const TriangleSetup* end() const { return data() + size_; }

 private:
  void Own() {
    owned_ = std::make_unique<SetupArena>();
    arena_ = owned_.get();
    first_ = size_ = 0;
  }
  SetupArena* arena_ = nullptr;
  size_t first_ = 0, size_ = 0;
  std::unique_ptr<SetupArena> owned_;
};

// Triangles of one fixed-size chunk of the input, in input order, with their tile bins
// as a compressed list: ids[offsets[t] .. offsets[t+1]) index tris for tile t. Which
// arena holds a chunk's records changes nothing but where they lie in memory.
struct BinnedChunk {
  SetupList tris;
  std::vector<uint32_t> offsets;
  std::vector<uint32_t> ids;
};

// Fills chunk.offsets/ids from chunk.tris' bounding boxes: two passes (count, then fill)
// into one compressed array.
void BinTriangles(const TileGrid& grid, BinnedChunk* chunk);

// The triangles binned to one tile, in submission order: what a tile kernel shades.
struct TileTriangles {
  const BinnedChunk* chunks = nullptr;
  size_t numChunks = 0;
  int tile = 0;
  TileRect rect{};

  // Whether no triangle was binned to the tile (in any chunk).
  bool Empty() const {
    for (size_t c = 0; c < numChunks; ++c)
      if (chunks[c].offsets[tile] != chunks[c].offsets[tile + 1]) return false;
    return true;
  }

  // Calls shadeTriangle(tri, walk) for each triangle; shadeTriangle calls walk(spanFn) to
  // have spanFn(y, x0, x1) called for the triangle's spans inside the tile.
  template <class TriangleFn>
  void ForEach(TriangleFn&& shadeTriangle) const {
    for (size_t c = 0; c < numChunks; ++c) {
      const BinnedChunk& chunk = chunks[c];
      const TriangleSetup* tris = chunk.tris.data();
      for (uint32_t i = chunk.offsets[tile], end = chunk.offsets[tile + 1]; i < end; ++i) {
        const TriangleSetup& tri = tris[chunk.ids[i]];
        shadeTriangle(tri, [&](auto&& spanFn) { WalkSpans(tri, rect.x0, rect.y0, rect.x1, rect.y1, spanFn); });
      }
    }
  }
};

}  // namespace fastshade::raster
