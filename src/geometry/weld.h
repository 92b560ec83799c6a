#pragma once
// The exact vertex weld: corners with the same key (position bits, -0 folded into +0, and
// whatever else a caller keys on) become one vertex, numbered in order of first use, the
// same result whatever the pieces, chunks and threads. Shared by ComputeSmoothNormals, the
// direct binary STL reader (src/io/stl_reader.cc) and the loaders' JoinIdenticalVertices.
// It depends on nothing but the standard library and the parallel loops.

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "fastshade/mesh.h"
#include "util/fresh_memory.h"
#include "util/parallel.h"

namespace fastshade::detail {

// ComputeSmoothNormals for a mesh that is already welded: no two positions with the same
// bits (-0 counted as +0), every vertex used, vertices numbered in order of first use by
// the index stream. Defined in src/geometry/mesh.cc. Indices must be in range.
void SmoothNormalsOfWelded(Mesh& mesh, float creaseAngleDegrees);

// Gives the mesh colours: cornerColors has one per corner (mesh.indices), and a vertex
// whose corners have different colours becomes one vertex per colour (same position and
// normal), numbered in order of first use; the triangles and their order are kept.
// Defined in src/geometry/mesh.cc.
void SplitVerticesByCornerColor(Mesh& mesh, const std::vector<Vec3>& cornerColors);

// Bit pattern of a float with -0 folded into +0. On the bits, so that it compiles to a
// conditional move: a float compare with zero is a compare and two branches per word,
// in the weld's first step, which runs it for every word of every corner.
inline uint32_t FoldedBits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return (u << 1) == 0 ? 0u : u;  // scalar meaning: f == 0.0f ? bits(+0) : bits(f)
}

inline uint64_t MixBits(uint64_t h) {
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdull;
  h ^= h >> 33;
  h *= 0xc4ceb9fe1a85ec53ull;
  h ^= h >> 33;
  return h;
}

template <size_t W>
using WeldKey = std::array<uint32_t, W>;

template <size_t W>
uint64_t HashWeldKey(const WeldKey<W>& k) {
  uint64_t h = 0x9e3779b97f4a7c15ull;
  for (size_t i = 0; i < W; i += 2) {
    uint64_t word = k[i];
    if (i + 1 < W) word |= uint64_t{k[i + 1]} << 32;
    h = MixBits(h ^ word);
  }
  return h;
}

// Number of pieces WeldCorners cuts n items into by default: one per worker thread, but
// none smaller than 16K items. The result never depends on it.
inline size_t DefaultWeldChunks(size_t n) {
  const size_t threads = static_cast<size_t>(std::max(1, parallel::MaxConcurrency()));
  return std::clamp<size_t>(n / 16384, 1, std::min<size_t>(threads, 64));
}

template <size_t W>
bool SameKey(const WeldKey<W>& a, const WeldKey<W>& b) {
  bool same = true;
  for (size_t i = 0; i < W; ++i) same &= a[i] == b[i];
  return same;
}

// A cheap hash for WeldCorners' cache of recent keys: one multiply per pair of words, no
// mixing rounds. Most corners hit that cache, so this runs once per corner and every
// operation in it counts: HashWeldKey's two mixing rounds per corner, or a multiply per
// word, would be a large share of the weld. Only the top bits are used: a product's top
// bits depend on every bit of both factors, so every bit of the key reaches them.
template <size_t W>
uint32_t RecentHash(const WeldKey<W>& k) {
  constexpr uint64_t kOdd[4] = {0x9e3779b97f4a7c15ull, 0xc2b2ae3d27d4eb4full,
                                0x165667b19e3779f9ull, 0xd6e8feb86659fd93ull};
  uint64_t h = 0;
  for (size_t i = 0; i < W; i += 2) {
    const uint64_t pair = i + 1 < W ? (uint64_t{k[i]} << 32 | k[i + 1]) : uint64_t{k[i]};
    h ^= pair * kOdd[(i / 2) % 4];
  }
  return static_cast<uint32_t>(h >> 32);
}

// An array filled by appending, of trivially copyable T: like a reserved std::vector
// without the vector's bookkeeping in the loop that appends (push_back's capacity check
// is a noticeable share of the weld's cache step) and without value-initializing what it
// reserves, so that only what is written is faulted in.
template <class T>
class AppendBuffer {
 public:
  void Reserve(size_t n) {
    if (n <= capacity_) return;
    std::unique_ptr<T[]> bigger(new T[n]);  // default-initialized: not touched
    AdviseHugePages(bigger.get(), n * sizeof(T));
    if (size_ > 0) std::memcpy(bigger.get(), data_.get(), size_ * sizeof(T));
    data_ = std::move(bigger);
    capacity_ = n;
  }
  void Push(const T& value) {
    if (size_ == capacity_) Reserve(std::max<size_t>(64, 2 * capacity_));
    data_[size_++] = value;
  }
  size_t size() const { return size_; }
  const T* data() const { return data_.get(); }

 private:
  std::unique_ptr<T[]> data_;
  size_t size_ = 0, capacity_ = 0;
};

// The weld's open-addressing table of a chunk's local vertices, 4 bytes a slot: id + 1 in
// the low idBits (0: free), the hash's top bits above them as a tag that settles most
// mismatches without fetching the key. Sized to be at most 0.7 full and not rounded up
// to a power of two (the home slot is the hash's low half scaled to the size): the
// tables are fresh memory, whose page faults can cost more than the table's work, so
// they are kept as small as the load factor allows. The caller compares keys.
struct WeldTable {
  std::vector<uint32_t> slots;
  uint32_t idMask = UINT32_MAX;  // the id field

  // maxIds: an upper bound on the ids ever stored (the chunk's corners).
  void Init(size_t slotCount, size_t maxIds) {
    const int idBits = std::bit_width(maxIds + 1);
    idMask = idBits >= 32 ? UINT32_MAX : (uint32_t{1} << idBits) - 1;
    ResizeFresh(slots, std::max<size_t>(slotCount, 64), 0u);
  }
  size_t Home(uint64_t h) const {
    return static_cast<size_t>((uint64_t{static_cast<uint32_t>(h)} * slots.size()) >> 32);
  }
  size_t Next(size_t s) const { return s + 1 == slots.size() ? 0 : s + 1; }
  uint32_t Tag(uint64_t h) const { return static_cast<uint32_t>(h >> 32) & ~idMask; }
  // The slot's id if the slot holds `tag`, else kNone (never called on a free slot).
  static constexpr uint32_t kNone = UINT32_MAX;
  uint32_t IdIfTag(uint32_t slot, uint32_t tag) const {
    return (slot & ~idMask) == tag ? (slot & idMask) - 1 : kNone;
  }
  bool Free(uint32_t slot) const { return (slot & idMask) == 0; }
  uint32_t Make(uint32_t id, uint32_t tag) const { return tag | (id + 1); }
  // Full enough to grow at `ids` entries.
  bool Crowded(size_t ids) const { return 10 * ids > 7 * slots.size(); }
  const uint32_t* SlotAddress(uint64_t h) const { return slots.data() + Home(h); }
};

// Welds n corners by an exact key. keysOf(begin, end, emit) calls emit(key) with the
// WeldKey<W> of each corner in [begin, end), in corner order (bit patterns, so equality is
// exact); it is called once per piece of up to 2^18 corners, concurrently for different
// pieces, and is the only place the weld reads the corners: every key it needs again (to
// compare, to look up in another chunk, to hand out) is one it kept. That is for the
// binary STL reader, whose keys come from a file read once, in order, in blocks. Writes
// index[c], the output vertex of corner c, vertices numbered in order of first
// occurrence; calls vertices.Resize(count) once, then vertices.Set(v, firstCorner, key)
// once for every output vertex v (concurrently for different v). With kFirstCorner
// false, firstCorner is 0 and the weld keeps 4 bytes less per candidate. The result is
// the sequential one whatever `chunks` is: each chunk of consecutive corners is welded with its own
// open-addressing table in parallel, then each chunk's keys are looked up in the earlier
// chunks' tables, and the vertices seen first in a chunk are numbered chunk by chunk. A
// small direct-mapped cache of recent keys in front of each table catches most repeats
// (meshes reuse a vertex within a few hundred triangles), so the big table is touched
// about once per vertex, not once per corner. Every step after the first is parallel over
// vertices or corners, not over chunks: with one chunk per thread, a loop over chunks 1..
// would leave each step to fewer threads than there are (to one, on two cores).
// expectedVertices sizes the tables (they grow when it is exceeded).
template <size_t W, bool kFirstCorner = true, class KeysOf, class Vertices>
void WeldCornerStream(size_t n, const KeysOf& keysOf, uint32_t* index, Vertices& vertices,
                      size_t chunks = 0, size_t expectedVertices = 0) {
  using Key = WeldKey<W>;
  constexpr uint32_t kEmpty = UINT32_MAX;
  constexpr uint64_t kNoLink = UINT64_MAX;
  struct Recent {
    Key key;
    uint32_t id;
  };
  // A piece: up to kPieceCorners consecutive corners of a chunk, through the cache of
  // recent keys on its own. The corners that miss the cache are its candidates; it keeps
  // their keys, in the arrays of the thread that ran it (one set of arrays a thread, so
  // that the pieces' fresh memory is as dense as one array's).
  constexpr int kPieceBits = 18;
  constexpr size_t kPieceCorners = size_t{1} << kPieceBits;
  struct Worker {
    AppendBuffer<uint32_t> candidateCorner;
    AppendBuffer<Key> candidateKey;
    std::vector<uint32_t> vertexOf;  // candidate -> local vertex of its chunk
  };
  struct Piece {
    size_t begin = 0, end = 0;
    size_t worker = 0, offset = 0;  // its candidates: worker's [offset, offset + count)
    size_t count = 0;
    const uint32_t* candidateCorner = nullptr;
    const Key* candidateKey = nullptr;
    uint32_t* vertexOf = nullptr;
  };
  struct Chunk {
    size_t begin = 0, end = 0;
    size_t pieceSize = 1, firstPiece = 0;  // its pieces: firstPiece.., pieceSize corners each
    WeldTable table;
    // local vertex -> its first candidate: piece (counted from the chunk's first) <<
    // kPieceBits | the candidate's number in that piece
    std::vector<uint32_t> first;
    std::vector<uint32_t> global;  // local vertex -> output vertex
    // local vertex -> (earlier chunk << 32 | its local vertex) when first seen there,
    // else kNoLink
    std::vector<uint64_t> link;
    size_t linked = 0, offset = 0;
  };
  if (chunks == 0) chunks = DefaultWeldChunks(n);
  chunks = std::clamp<size_t>(chunks, 1, std::max<size_t>(n, 1));
  if (expectedVertices == 0) expectedVertices = n / 6;
  std::vector<Chunk> parts(chunks);
  std::vector<Piece> pieces;
  for (size_t j = 0; j < chunks; ++j) {
    Chunk& part = parts[j];
    part.begin = n * j / chunks;
    part.end = n * (j + 1) / chunks;
    const size_t count = part.end - part.begin;
    const size_t pieceCount = std::max<size_t>(1, (count + kPieceCorners - 1) / kPieceCorners);
    part.pieceSize = std::max<size_t>(1, (count + pieceCount - 1) / pieceCount);
    part.firstPiece = pieces.size();
    for (size_t b = part.begin; b < part.end; b += part.pieceSize) {
      Piece piece;
      piece.begin = b;
      piece.end = std::min(part.end, b + part.pieceSize);
      pieces.push_back(piece);
    }
  }
  auto candidate = [&](const Chunk& part, uint32_t code) -> const Piece& {
    return pieces[part.firstPiece + (code >> kPieceBits)];
  };
  auto keyOf = [&](const Chunk& part, uint32_t u) -> const Key& {
    const uint32_t code = part.first[u];
    return candidate(part, code).candidateKey[code & (kPieceCorners - 1)];
  };

  auto find = [&](const Chunk& part, const Key& k, uint64_t h) -> uint32_t {
    const WeldTable& table = part.table;
    const uint32_t tag = table.Tag(h);
    for (size_t s = table.Home(h);; s = table.Next(s)) {
      const uint32_t slot = table.slots[s];
      if (table.Free(slot)) return kEmpty;
      const uint32_t id = table.IdIfTag(slot, tag);
      if (id != WeldTable::kNone && SameKey<W>(keyOf(part, id), k)) return id;
    }
  };
  auto place = [](WeldTable& table, uint32_t id, uint64_t h) {
    size_t s = table.Home(h);
    while (!table.Free(table.slots[s])) s = table.Next(s);
    table.slots[s] = table.Make(id, table.Tag(h));
  };

  // 1. (a) Every piece through the cache of recent keys, in corner order: a corner that
  // hits it takes the cached key's candidate, a corner that misses it becomes a candidate
  // and keeps its key (the first corner of every key is one, since its key cannot be
  // cached yet). index[c] holds corner c's candidate until step 4. The pieces go to the
  // threads as they come free, each thread with one cache, cleared for every piece: with
  // a thread per chunk the step would be as slow as the slowest core, and the cores of a
  // shared machine do not run it (file reads and all) at the same speed.
  std::atomic<size_t> nextPiece{0};
  std::vector<Worker> workers(
      std::min(pieces.size(), static_cast<size_t>(std::max(1, parallel::MaxConcurrency()))));
  parallel::For(size_t{0}, workers.size(), [&](size_t w) {
    Worker& worker = workers[w];
    // Room for every candidate there may be: only what is written is faulted in.
    const size_t expected = std::min(n, expectedVertices + 16);
    if constexpr (kFirstCorner) worker.candidateCorner.Reserve(expected + expected / 4);
    worker.candidateKey.Reserve(expected + expected / 4);
    constexpr int kRecentBits = 14;
    std::vector<Recent> recent(size_t{1} << kRecentBits);
    for (size_t p; (p = nextPiece.fetch_add(1)) < pieces.size();) {
      Piece& piece = pieces[p];
      std::fill(recent.begin(), recent.end(), Recent{Key{}, kEmpty});
      piece.worker = w;
      piece.offset = worker.candidateKey.size();
      size_t c = piece.begin;
      keysOf(piece.begin, piece.end, [&](const Key& k) {
        Recent& r = recent[RecentHash<W>(k) >> (32 - kRecentBits)];
        if (r.id == kEmpty || !SameKey<W>(r.key, k)) {
          r = {k, static_cast<uint32_t>(worker.candidateKey.size() - piece.offset)};
          if constexpr (kFirstCorner) worker.candidateCorner.Push(static_cast<uint32_t>(c));
          worker.candidateKey.Push(k);
        }
        index[c++] = r.id;
      });
      piece.count = worker.candidateKey.size() - piece.offset;
    }
    ResizeFresh(worker.vertexOf, worker.candidateKey.size());
  });
  for (Piece& piece : pieces) {
    Worker& worker = workers[piece.worker];
    if constexpr (kFirstCorner) {
      piece.candidateCorner = worker.candidateCorner.data() + piece.offset;
    }
    piece.candidateKey = worker.candidateKey.data() + piece.offset;
    piece.vertexOf = worker.vertexOf.data() + piece.offset;
  }
  // (b) Each chunk's candidates look up or insert their keys in the chunk's table, in
  // candidate order, which is corner order, so local vertices are numbered in order of
  // first corner. Splitting (a) from (b) is for speed: a table slot is a cache miss (the
  // table is megabytes), and in one loop each corner that missed the recent cache would
  // wait for it; (b) knows its keys ahead, so it prefetches their slots kAhead
  // candidates early.
  parallel::For(size_t{0}, chunks, [&](size_t j) {
    Chunk& part = parts[j];
    const size_t count = part.end - part.begin;
    const size_t expected = std::min(count, expectedVertices * count / std::max<size_t>(n, 1) + 16);
    // At most 0.7 full (0.6 when the guess is right); doubled when more keys are
    // distinct than expected.
    part.table.Init(expected * 5 / 3, count);
    ReserveFresh(part.first, expected);
    constexpr size_t kAhead = 16;
    uint64_t ahead[kAhead];
    for (size_t q = part.firstPiece; q < pieces.size() && pieces[q].begin < part.end; ++q) {
      Piece& piece = pieces[q];
      const auto pieceCode = static_cast<uint32_t>((q - part.firstPiece) << kPieceBits);
      const size_t candidates = piece.count;
      auto hashAhead = [&](size_t i) {
        const uint64_t h = HashWeldKey<W>(piece.candidateKey[i]);
        ahead[i % kAhead] = h;
        __builtin_prefetch(part.table.SlotAddress(h));
      };
      for (size_t i = 0; i < std::min(kAhead, candidates); ++i) hashAhead(i);
      for (size_t i = 0; i < candidates; ++i) {
        const uint64_t h = ahead[i % kAhead];
        if (i + kAhead < candidates) hashAhead(i + kAhead);
        const Key& k = piece.candidateKey[i];
        WeldTable& table = part.table;
        const uint32_t tag = table.Tag(h);
        for (size_t s = table.Home(h);; s = table.Next(s)) {
          const uint32_t slot = table.slots[s];
          if (table.Free(slot)) {
            const auto id = static_cast<uint32_t>(part.first.size());
            table.slots[s] = table.Make(id, tag);
            part.first.push_back(pieceCode | static_cast<uint32_t>(i));
            piece.vertexOf[i] = id;
            if (table.Crowded(part.first.size())) {
              WeldTable bigger;
              bigger.Init(2 * table.slots.size(), count);
              for (uint32_t v = 0; v < part.first.size(); ++v) {
                place(bigger, v, HashWeldKey<W>(keyOf(part, v)));
              }
              table = std::move(bigger);
            }
            break;
          }
          const uint32_t id = table.IdIfTag(slot, tag);
          if (id != WeldTable::kNone && SameKey<W>(keyOf(part, id), k)) {
            piece.vertexOf[i] = id;
            break;
          }
        }
      }
    }
  });

  // 2. Keys a chunk shares with an earlier one belong to the earliest such chunk. The
  // local vertices of chunks 1.. are numbered flat: chunk j's are [flat[j], flat[j + 1]).
  std::vector<size_t> flat(chunks + 1, 0);
  for (size_t j = 0; j < chunks; ++j) flat[j + 1] = flat[j] + (j == 0 ? 0 : parts[j].first.size());
  auto chunkOf = [](const std::vector<size_t>& starts, size_t i) {
    return static_cast<size_t>(std::upper_bound(starts.begin(), starts.end(), i) - starts.begin()) - 1;
  };
  parallel::For(size_t{1}, chunks, [&](size_t j) { parts[j].link.resize(parts[j].first.size()); });
  parallel::ForRanges(0, flat[chunks], 4096, [&](size_t lo, size_t hi) {
    // Every key here is looked up in tables far bigger than the caches: the slots of the
    // keys kAhead places ahead are prefetched so that the waits overlap.
    constexpr size_t kAhead = 8;
    uint64_t ahead[kAhead];
    auto look = [&](size_t f, size_t j) {
      while (f >= flat[j + 1]) ++j;
      const uint64_t h = HashWeldKey<W>(keyOf(parts[j], static_cast<uint32_t>(f - flat[j])));
      ahead[f % kAhead] = h;
      for (size_t i = 0; i < j; ++i) __builtin_prefetch(parts[i].table.SlotAddress(h));
    };
    const size_t j0 = chunkOf(flat, lo);
    for (size_t f = lo; f < std::min(lo + kAhead, hi); ++f) look(f, j0);
    for (size_t j = j0, f = lo; f < hi; ++f) {
      while (f >= flat[j + 1]) ++j;
      Chunk& part = parts[j];
      const auto u = static_cast<uint32_t>(f - flat[j]);
      const Key& k = keyOf(part, u);
      const uint64_t h = ahead[f % kAhead];
      if (f + kAhead < hi) look(f + kAhead, j);
      uint64_t link = kNoLink;
      for (uint32_t i = 0; i < j; ++i) {
        const uint32_t v = find(parts[i], k, h);
        if (v != kEmpty) {
          link = (uint64_t{i} << 32) | v;
          break;
        }
      }
      part.link[u] = link;
    }
  });
  parallel::For(size_t{1}, chunks, [&](size_t j) {
    Chunk& part = parts[j];
    part.linked = static_cast<size_t>(
        std::count_if(part.link.begin(), part.link.end(), [](uint64_t l) { return l != kNoLink; }));
  });
  size_t total = 0;
  for (Chunk& part : parts) {
    part.offset = total;
    total += part.first.size() - part.linked;
  }
  // 3. Number the vertices seen first in each chunk and hand them out, then resolve the
  // links. The tables go first, so that the caller's vertex arrays can take their memory
  // (memory a process frees and takes again is already faulted in; fresh memory costs
  // its page faults).
  for (Chunk& part : parts) part.table = {};
  vertices.Resize(total);
  // Chunk 0's local vertices are output vertices 0.. as they are (it has no links and
  // the offset 0), so it has no global array.
  parallel::For(size_t{0}, chunks, [&](size_t j) {
    Chunk& part = parts[j];
    if (j > 0) ResizeFresh(part.global, part.first.size());
    auto next = static_cast<uint32_t>(part.offset);
    for (size_t u = 0; u < part.first.size(); ++u) {
      if (j == 0 || part.link[u] == kNoLink) {
        const uint32_t code = part.first[u];
        const Piece& piece = candidate(part, code);
        const uint32_t i = code & (kPieceCorners - 1);
        vertices.Set(next, kFirstCorner ? piece.candidateCorner[i] : 0u, piece.candidateKey[i]);
        if (j > 0) part.global[u] = next;
        ++next;
      }
    }
  });
  parallel::ForRanges(0, flat[chunks], 4096, [&](size_t lo, size_t hi) {
    for (size_t j = chunkOf(flat, lo), f = lo; f < hi; ++f) {
      while (f >= flat[j + 1]) ++j;
      Chunk& part = parts[j];
      const size_t u = f - flat[j];
      const uint64_t link = part.link[u];
      if (link == kNoLink) continue;
      const size_t earlier = link >> 32;
      const auto local = static_cast<uint32_t>(link);
      part.global[u] = earlier == 0 ? local : parts[earlier].global[local];
    }
  });
  // 4. Candidates to output vertices, in one pass over the corners, piece by piece.
  std::vector<size_t> pieceBegins(pieces.size() + 1, n);
  std::vector<const uint32_t*> pieceGlobal(pieces.size());
  for (size_t j = 0; j < chunks; ++j) {
    for (size_t q = parts[j].firstPiece; q < pieces.size() && pieces[q].begin < parts[j].end; ++q) {
      pieceBegins[q] = pieces[q].begin;
      pieceGlobal[q] = j == 0 ? nullptr : parts[j].global.data();
    }
  }
  parallel::ForRanges(0, n, 16384, [&](size_t lo, size_t hi) {
    for (size_t q = chunkOf(pieceBegins, lo), c = lo; c < hi;) {
      while (c >= pieces[q].end) ++q;
      const uint32_t* vertexOf = pieces[q].vertexOf;
      const uint32_t* global = pieceGlobal[q];
      const size_t end = std::min(hi, pieces[q].end);
      if (global == nullptr) {
        for (; c < end; ++c) index[c] = vertexOf[index[c]];  // chunk 0: global[u] = u
      } else {
        for (; c < end; ++c) index[c] = global[vertexOf[index[c]]];
      }
    }
  });
}

// WeldCornerStream for corners whose keys can be had in any order: keyOf(c) gives corner
// c's WeldKey<W> (called once per corner, concurrently). Returns firstCorner[v], the
// first corner of output vertex v (increasing).
template <size_t W, class KeyOf>
std::vector<uint32_t> WeldCorners(size_t n, const KeyOf& keyOf, uint32_t* index,
                                  size_t chunks = 0, size_t expectedVertices = 0) {
  struct FirstCorners {
    std::vector<uint32_t> first;
    void Resize(size_t count) { ResizeFresh(first, count); }
    void Set(uint32_t v, uint32_t corner, const WeldKey<W>&) { first[v] = corner; }
  } vertices;
  auto keysOf = [&](size_t begin, size_t end, const auto& emit) {
    for (size_t c = begin; c < end; ++c) emit(keyOf(c));
  };
  WeldCornerStream<W>(n, keysOf, index, vertices, chunks, expectedVertices);
  return std::move(vertices.first);
}

}  // namespace fastshade::detail
