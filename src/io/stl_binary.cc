// The direct binary STL reader. Binary STL is an 80-byte header, a uint32 facet count and
// 50 bytes per facet (normal, three corners, a 16-bit attribute). assimp's importer was
// the bottleneck of loading one: for a 1M-triangle file (50 MB) on the 2-core dev VM, the
// whole LoadModel took ~1.3 s of CPU when the machine was quiet, of which assimp's read
// (copying the file, a vertex and a normal array per corner, face arrays) and our
// copies of its output were most; a third of it was page faults on fresh memory. This
// reader maps the file and welds straight from it, so the only large allocations are
// the output mesh. Everything else (ASCII STL, every other format) still goes through
// assimp. For a file whose normals are computed, LoadModelWithAssimp gives the same mesh,
// bit for bit; for one with facet normals, the same corners (each corner's position and
// normal, bit for bit), each corner a vertex of its own (below). The tests hold the two
// to that, so the image does not depend on the reader.

#include "io/stl_binary.h"
#include "io/ai_vector.h"
#include "parallel/parallel.h"

#include <assimp/types.h>
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <new>
#include <string>
#include <vector>

#include "fastshade/error.h"

namespace fastshade::detail {

namespace {

[[noreturn]] void Fail(const std::string& path, const std::string& problem) {
  throw Error(path + ": " + problem);
}

// The file's bytes: mapped read-only (no copy, no fresh memory), or read when mapping is
// not possible.
class FileBytes {
 public:
  explicit FileBytes(const std::string& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) Fail(path, std::string("cannot open (") + std::strerror(errno) + ")");
    struct stat st {};
    if (::fstat(fd, &st) != 0) {
      const int err = errno;
      ::close(fd);
      Fail(path, std::string("cannot open (") + std::strerror(err) + ")");
    }
    size_ = static_cast<size_t>(st.st_size);
    if (size_ > 0) {
      void* p = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
      if (p != MAP_FAILED) {
        mapped_ = true;
        data_ = static_cast<const unsigned char*>(p);
      } else {
        copy_.resize(size_);
        size_t done = 0;
        while (done < size_) {
          const ssize_t got = ::read(fd, copy_.data() + done, size_ - done);
          if (got < 0 && errno == EINTR) continue;
          if (got <= 0) {
            ::close(fd);
            Fail(path, "read error");
          }
          done += static_cast<size_t>(got);
        }
        data_ = copy_.data();
      }
    }
    ::close(fd);
  }
  ~FileBytes() {
    if (mapped_) ::munmap(const_cast<unsigned char*>(data_), size_);
  }
  FileBytes(const FileBytes&) = delete;
  FileBytes& operator=(const FileBytes&) = delete;

  const unsigned char* data() const { return data_; }
  size_t size() const { return size_; }

 private:
  const unsigned char* data_ = nullptr;
  size_t size_ = 0;
  bool mapped_ = false;
  std::vector<unsigned char> copy_;
};

constexpr size_t kHeader = 84, kFacet = 50;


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
  const FileBytes file(path);
  if (file.size() != kHeader + kFacet * uint64_t{triangles}) {
    Fail(path, "the file changed while it was read");
  }
  const unsigned char* facets = file.data() + kHeader;
  auto facet = [&](size_t t) { return facets + kFacet * t; };
  const size_t corners = 3 * size_t{triangles};

  Mesh mesh;
  ResizeFresh(mesh.indices, corners);
  auto corner = [&](size_t c) { return facet(c / 3) + 12 + 12 * (c % 3); };
  // The first non-finite corner is the error assimp's path reports (CheckRawScene). It is
  // found among the welded positions rather than in a pass over every corner: a corner has
  // the bits of its vertex's first corner, and vertices are numbered in order of first
  // corner, so it is the first corner of the lowest-numbered non-finite vertex. The weld
  // itself compares bits only, so non-finite keys do it no harm.
  std::atomic<size_t> firstBad{SIZE_MAX};
  auto noteBad = [&](size_t v) {
    size_t seen = firstBad.load();
    while (v < seen && !firstBad.compare_exchange_weak(seen, v)) {
    }
  };
  auto failIfBad = [&](const std::vector<uint32_t>& first) {
    if (firstBad.load() == SIZE_MAX) return;
    Fail(path, "vertex with non-finite coordinates " + Format3(Read3(corner(first[firstBad.load()]))));
  };
  // The bits of the position as is: Position's + 0 already turned -0 into +0, so
  // FoldedBits would change nothing.
  static_assert(sizeof(Vec3) == sizeof(WeldKey<3>));
  auto positionKey = [&](size_t c) {
    const Vec3 p = Position(corner(c));
    WeldKey<3> key;
    std::memcpy(key.data(), &p, sizeof key);
    return key;
  };
  // File normals, when every facet has a usable one (finite and non-zero; otherwise,
  // e.g. the all-zero normals many writers emit, the mesh gets computed normals). Every
  // facet is flat, so a corner could share a vertex only with corners of the same
  // position and the same facet normal, which on a curved surface is none: the exact
  // weld (JoinIdenticalVertices on the assimp path) cost most of a 1M-triangle load and
  // left ~3 vertices per facet anyway. So every corner is a vertex of its own, written in
  // one parallel pass over the file, which also checks the normals. A vertex that another
  // reader would share only repeats that vertex's bits, so the image is the same (the
  // triangle stage transforms such a mesh per corner anyway, geometry::TransformPerCorner);
  // the tests hold every corner to the assimp path's bits. A file whose first normal is
  // unusable (a file of zero normals) is not read here at all.
  auto LoadFacetNormals = [&](Mesh& out) {
    auto usableNormal = [&](size_t t) {
      const aiVector3D raw = Read3(facet(t));
      return Finite(raw) && raw.SquareLength() > 1e-24f;
    };
    if (!usableNormal(0)) return false;
    // Two fresh arrays of 36 MB for 1M facets: each is faulted in (and zeroed by the
    // kernel) on a thread of its own, which halved this step on two cores.
    parallel::For(0, 2, [&](int i) { ResizeFresh(i == 0 ? out.positions : out.normals, corners); });
    constexpr size_t kBlockFacets = 16384;
    const size_t blockCount = (size_t{triangles} + kBlockFacets - 1) / kBlockFacets;
    std::vector<size_t> blockBad(blockCount, SIZE_MAX);  // per block: its first non-finite corner
    std::atomic<bool> usable{true};
    parallel::For(size_t{0}, blockCount, [&](size_t b) {
      const size_t t0 = b * kBlockFacets, t1 = std::min<size_t>(triangles, t0 + kBlockFacets);
      for (size_t t = t0; t < t1; ++t) {
        if (!usableNormal(t)) usable.store(false, std::memory_order_relaxed);
        if (!usable.load(std::memory_order_relaxed)) return;
        const Vec3 n = UnitNormal(facet(t));
        for (size_t c = 3 * t; c < 3 * t + 3; ++c) {
          const Vec3 p = Position(corner(c));
          if (!FinitePosition(p)) {
            blockBad[b] = std::min(blockBad[b], c);
          }
          out.positions[c] = p;
          out.normals[c] = n;
          out.indices[c] = static_cast<uint32_t>(c);
        }
      }
    });
    if (!usable.load()) {
      out.positions = {};
      out.normals = {};
      return false;
    }
    // The first non-finite corner in the file is the error assimp's path reports.
    for (const size_t bad : blockBad) {
      if (bad != SIZE_MAX) Fail(path, "vertex with non-finite coordinates " + Format3(Read3(corner(bad))));
    }
    return true;
  };

  if (LoadFacetNormals(mesh)) return mesh;

  // Computed normals: weld by position, then smooth (ComputeSmoothNormals' own steps).
  const std::vector<uint32_t> first = WeldCorners<3>(corners, positionKey, mesh.indices.data());
  ResizeFresh(mesh.positions, first.size());
  parallel::ForRanges(0, first.size(), 16384, [&](size_t lo, size_t hi) {
    for (size_t v = lo; v < hi; ++v) {
      const Vec3 p = Position(corner(first[v]));
      mesh.positions[v] = p;
      if (!FinitePosition(p)) {
        noteBad(v);
        break;
      }
    }
  });
  failIfBad(first);
  SmoothNormalsOfWelded(mesh, options.crease_angle_deg);
  return mesh;
}

}  // namespace fastshade::detail
