// The direct binary STL reader. Binary STL is an 80-byte header, a uint32 facet count and
// 50 bytes per facet (normal, three corners, a 16-bit attribute). assimp's importer was
// the bottleneck of loading one: for a 1M-triangle file (50 MB) on the 2-core dev VM, the
// whole LoadModel took ~1.3 s of CPU when the machine was quiet, of which assimp's read
// (copying the file, a vertex and a normal array per corner, face arrays) and our
// copies of its output were most; a third of it was page faults on fresh memory. This
// reader streams the file in small blocks (StlFile) and welds straight from them, so the
// only large allocations are the output mesh and the weld's tables. Everything else
// (ASCII STL, every other format) still goes through assimp. For a file whose normals are
// computed, LoadModelWithAssimp gives the same mesh, bit for bit; for one with facet
// normals, the same corners (each corner's position and normal, bit for bit), each corner
// a vertex of its own (below). The tests hold the two to that, so the image does not
// depend on the reader.

#include "io/stl_binary.h"
#include "io/ai_vector.h"
#include "io/reader_util.h"
#include "util/parallel.h"

#include <assimp/types.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "fastshade/error.h"

namespace fastshade::detail {

namespace {

using io::Fail;

constexpr size_t kHeader = 84, kFacet = 50;

// The file, read by pread in blocks that stay in the cache, never mapped. On the dev VMs
// a page of a mapped file costs ~2.3 us the first time the process touches it, even when
// it is in the page cache and mapped up front (MAP_POPULATE): for a 1M-triangle file
// (50 MB, 12.8K pages) that was ~29 ms of CPU in the weld's first step, more than the step
// itself. Reading the whole file into fresh memory instead costs its page faults, which
// on these VMs can be slower still. pread copies through the kernel's own mapping into a
// block that is reused, so neither cost arises.
class StlFile {
 public:
  StlFile(const std::string& path, uint32_t triangles) : path_(path) {
    fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0) Fail(path, std::string("cannot open (") + std::strerror(errno) + ")");
    struct stat st {};
    if (::fstat(fd_, &st) != 0 ||
        static_cast<uint64_t>(st.st_size) != kHeader + kFacet * uint64_t{triangles}) {
      ::close(fd_);
      Fail(path, "the file changed while it was read");
    }
  }
  ~StlFile() { ::close(fd_); }
  StlFile(const StlFile&) = delete;
  StlFile& operator=(const StlFile&) = delete;

  // Facets [first, first + count) into out (kFacet bytes each).
  void ReadFacets(size_t first, size_t count, unsigned char* out) const {
    const size_t bytes = kFacet * count;
    size_t done = 0;
    while (done < bytes) {
      const ssize_t got = ::pread(fd_, out + done, bytes - done,
                                  static_cast<off_t>(kHeader + kFacet * first + done));
      if (got < 0 && errno == EINTR) continue;
      if (got < 0) Fail(path_, std::string("read error (") + std::strerror(errno) + ")");
      if (got == 0) Fail(path_, "the file changed while it was read");
      done += static_cast<size_t>(got);
    }
  }

  // visit(facets, t, count) for consecutive blocks of facets t.. that cover [t0, t1), in
  // order; `facets` points at facet t, kFacet bytes a facet. 1024 facets (51 KB) a block:
  // one system call per ~3K corners, and the block stays in L2 while it is used.
  template <class Visit>
  void StreamFacets(size_t t0, size_t t1, const Visit& visit) const {
    constexpr size_t kStream = 1024;
    const std::unique_ptr<unsigned char[]> block(new unsigned char[kStream * kFacet]);
    for (size_t t = t0; t < t1; t += kStream) {
      const size_t count = std::min(kStream, t1 - t);
      ReadFacets(t, count, block.get());
      visit(block.get(), t, count);
    }
  }

 private:
  std::string path_;
  int fd_ = -1;
};


aiVector3D Read3(const unsigned char* p) {
  float f[3];
  std::memcpy(f, p, sizeof f);
  return {f[0], f[1], f[2]};
}

// What the assimp path does to a position: the root node's identity transform, under
// which x becomes x + 0 (so -0 turns into +0; the values are finite here).
Vec3 Position(const unsigned char* p) {
  const aiVector3D v = Read3(p);
  return Vec3(v.x + 0.0f, v.y + 0.0f, v.z + 0.0f);
}

bool FinitePosition(Vec3 p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

// What the assimp path does to a file normal: the identity normal matrix, then unit length
// (model_loader.cc, MergeInstances), with the same aiVector3D arithmetic.
Vec3 UnitNormal(const unsigned char* p) {
  const aiMatrix3x3 identity;
  aiVector3D n = identity * Read3(p);
  const float len = n.Length();
  n = len > 0.0f ? n / len : aiVector3D(0, 1, 0);
  return Vec3(n.x, n.y, n.z);
}

}  // namespace

Mesh LoadBinaryStl(const std::string& path, uint32_t triangles, const LoadOptions& options) {
  const StlFile file(path, triangles);
  const size_t corners = 3 * size_t{triangles};
  // The first non-finite corner is the error assimp's path reports (CheckRawScene); its
  // raw bits are read again for the message.
  auto failAtCorner = [&](size_t c) {
    unsigned char facet[kFacet];
    file.ReadFacets(c / 3, 1, facet);
    Fail(path, "vertex with non-finite coordinates " + Format3(Read3(facet + 12 + 12 * (c % 3))));
  };

  Mesh mesh;
  ResizeFresh(mesh.indices, corners);
  // File normals, when every facet has a usable one (finite and non-zero; otherwise,
  // e.g. the all-zero normals many writers emit, the mesh gets computed normals). Every
  // facet is flat, so a corner could share a vertex only with corners of the same
  // position and the same facet normal, which on a curved surface is none: the exact
  // weld (JoinIdenticalVertices on the assimp path) cost most of a 1M-triangle load and
  // left ~3 vertices per facet anyway. So every corner is a vertex of its own, written in
  // one parallel pass over the file, which also checks the normals. A vertex that another
  // reader would share only repeats that vertex's bits, so the image is the same (the
  // triangle stage transforms such a mesh per corner anyway, render::TransformPerCorner);
  // the tests hold every corner to the assimp path's bits. A file whose first normal is
  // unusable (a file of zero normals) is not read here at all.
  auto LoadFacetNormals = [&](Mesh& out) {
    auto usableNormal = [](const unsigned char* facet) {
      const aiVector3D raw = Read3(facet);
      return Finite(raw) && raw.SquareLength() > 1e-24f;
    };
    {
      unsigned char facet[kFacet];
      file.ReadFacets(0, 1, facet);
      if (!usableNormal(facet)) return false;
    }
    // Two fresh arrays of 36 MB for 1M facets: each is faulted in (and zeroed by the
    // kernel) on a thread of its own, which halved this step on two cores.
    parallel::For(0, 2, [&](int i) { ResizeFresh(i == 0 ? out.positions : out.normals, corners); });
    constexpr size_t kBlockFacets = 16384;
    const size_t blockCount = (size_t{triangles} + kBlockFacets - 1) / kBlockFacets;
    std::vector<size_t> blockBad(blockCount, SIZE_MAX);  // per block: its first non-finite corner
    std::atomic<bool> usable{true};
    parallel::For(size_t{0}, blockCount, [&](size_t b) {
      const size_t t0 = b * kBlockFacets, t1 = std::min<size_t>(triangles, t0 + kBlockFacets);
      file.StreamFacets(t0, t1, [&](const unsigned char* facets, size_t first, size_t count) {
        for (size_t t = first; t < first + count; ++t) {
          const unsigned char* facet = facets + kFacet * (t - first);
          if (!usableNormal(facet)) usable.store(false, std::memory_order_relaxed);
          if (!usable.load(std::memory_order_relaxed)) return;
          const Vec3 n = UnitNormal(facet);
          for (size_t k = 0; k < 3; ++k) {
            const size_t c = 3 * t + k;
            const Vec3 p = Position(facet + 12 + 12 * k);
            if (!FinitePosition(p)) blockBad[b] = std::min(blockBad[b], c);
            out.positions[c] = p;
            out.normals[c] = n;
            out.indices[c] = static_cast<uint32_t>(c);
          }
        }
      });
    });
    if (!usable.load()) {
      out.positions = {};
      out.normals = {};
      return false;
    }
    // The first non-finite corner in the file is the error assimp's path reports.
    for (const size_t bad : blockBad) {
      if (bad != SIZE_MAX) failAtCorner(bad);
    }
    return true;
  };

  if (LoadFacetNormals(mesh)) return mesh;

  // Computed normals: weld by position, then smooth (ComputeSmoothNormals' own steps).
  // A corner's key is the bits of its position as the assimp path has it: Position's + 0
  // already turned -0 into +0, so FoldedBits would change nothing. The weld reads each
  // chunk's facets once, in order; it hands out the key of every vertex, which is its
  // position.
  static_assert(sizeof(Vec3) == sizeof(WeldKey<3>));
  auto keyAt = [](const unsigned char* p) {
    const Vec3 position = Position(p);
    WeldKey<3> key;
    std::memcpy(key.data(), &position, sizeof key);
    return key;
  };
  auto keysOf = [&](size_t begin, size_t end, const auto& emit) {
    auto block = [&](const unsigned char* facets, size_t first, size_t count) {
      size_t c = std::max(begin, 3 * first);
      const size_t hi = std::min(end, 3 * (first + count));
      auto corner = [&](size_t i) { return facets + kFacet * (i / 3 - first) + 12 + 12 * (i % 3); };
      // Whole facets in a loop of their own, a corner's address without a division by 3
      // (a quarter of this step); a piece may begin or end inside a facet.
      for (; c < hi && c % 3 != 0; ++c) emit(keyAt(corner(c)));
      const unsigned char* p = c < hi ? corner(c) : nullptr;
      for (; c + 3 <= hi; c += 3, p += kFacet) {
        emit(keyAt(p));
        emit(keyAt(p + 12));
        emit(keyAt(p + 24));
      }
      for (; c < hi; ++c) emit(keyAt(corner(c)));
    };
    file.StreamFacets(begin / 3, (end + 2) / 3, block);
  };
  // Positions, and the lowest-numbered non-finite vertex: a corner has the bits of its
  // vertex's first corner, and vertices are numbered in order of first corner, so that
  // vertex's first corner is the first non-finite corner of the file (found from the
  // indices, on the error path only). The weld itself compares bits only, so non-finite
  // keys do it no harm.
  struct Positions {
    explicit Positions(std::vector<Vec3>& out) : positions(out) {}
    std::vector<Vec3>& positions;
    std::atomic<uint32_t> badVertex{UINT32_MAX};
    void Resize(size_t count) { ResizeFresh(positions, count); }
    void Set(uint32_t v, uint32_t, const WeldKey<3>& key) {
      float xyz[3];
      std::memcpy(xyz, key.data(), sizeof xyz);
      const Vec3 p(xyz[0], xyz[1], xyz[2]);
      positions[v] = p;
      if (!FinitePosition(p)) {
        uint32_t seen = badVertex.load();
        while (v < seen && !badVertex.compare_exchange_weak(seen, v)) {
        }
      }
    }
  } vertices(mesh.positions);
  WeldCornerStream<3, false>(corners, keysOf, mesh.indices.data(), vertices);
  if (const uint32_t bad = vertices.badVertex.load(); bad != UINT32_MAX) {
    const auto corner = std::find(mesh.indices.begin(), mesh.indices.end(), bad);
    failAtCorner(static_cast<size_t>(corner - mesh.indices.begin()));
  }
  SmoothNormalsOfWelded(mesh, options.crease_angle_deg);
  return mesh;
}

}  // namespace fastshade::detail
