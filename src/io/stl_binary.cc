// The direct binary STL reader. Binary STL is an 80-byte header, a uint32 facet count and
// 50 bytes per facet (normal, three corners, a 16-bit attribute). assimp's importer was
// the bottleneck of loading one: for a 1M-triangle file (50 MB) on the 2-core dev VM, the
// whole LoadModel took ~1.3 s of CPU when the machine was quiet, of which assimp's read
// (copying the file, a vertex and a normal array per corner, face arrays) and our
// copies of its output were most; a third of it was page faults on fresh memory. This
// reader maps the file and welds straight from it, so the only large allocations are
// the output mesh. Everything else (ASCII STL, every other format) still goes through
// assimp; LoadModelWithAssimp gives the same mesh for a binary STL, bit for bit, and the
// tests hold the two to that.

#include "io/stl_binary.h"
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

bool Finite(const aiVector3D& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

std::string Format3(const aiVector3D& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%g, %g, %g)", v.x, v.y, v.z);
  return buf;
}

// What the assimp path does to a position: the root node's identity transform, under
// which x becomes x + 0 (so -0 turns into +0; the values are finite here).
Vec3 Position(const unsigned char* p) {
  const aiVector3D v = Read3(p);
  return Vec3(v.x + 0.0f, v.y + 0.0f, v.z + 0.0f);
}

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

  // Whether every facet normal is usable (finite, non-zero; otherwise, e.g. the all-zero
  // normals many writers emit, the mesh gets computed normals). Stops at the first
  // unusable one, so a file of zero normals is not read here at all.
  std::atomic<bool> normalsUsable{true};
  parallel::ForRanges(0, triangles, 16384, [&](size_t lo, size_t hi) {
    for (size_t t = lo; t < hi && normalsUsable.load(std::memory_order_relaxed); ++t) {
      const aiVector3D n = Read3(facet(t));
      if (!(Finite(n) && n.SquareLength() > 1e-24f)) normalsUsable.store(false, std::memory_order_relaxed);
    }
  });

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
  auto positionKey = [&](size_t c) {
    const Vec3 p = Position(corner(c));
    return WeldKey<3>{FoldedBits(p.x), FoldedBits(p.y), FoldedBits(p.z)};
  };
  if (!normalsUsable.load()) {
    // Computed normals: weld by position, then smooth (ComputeSmoothNormals' own steps).
    const std::vector<uint32_t> first = WeldCorners<3>(corners, positionKey, mesh.indices.data());
    ResizeFresh(mesh.positions, first.size());
    parallel::ForRanges(0, first.size(), 16384, [&](size_t lo, size_t hi) {
      for (size_t v = lo; v < hi; ++v) {
        const Vec3 p = Position(corner(first[v]));
        mesh.positions[v] = p;
        if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))) {
          noteBad(v);
          break;
        }
      }
    });
    failIfBad(first);
    SmoothNormalsOfWelded(mesh, options.crease_angle_deg);
    return mesh;
  }

  // File normals: one vertex per distinct (position, unit normal), numbered in order of
  // first use, which is what JoinIdenticalVertices on the assimp path gives. Hashing the
  // whole key of every corner was the slow part (most of a 1M-triangle load): every
  // facet brings a new normal, so nearly every corner missed the cache of recent keys and
  // went to a table of millions of slots. But two corners can share a vertex only if they
  // share a position, and a position has only a few corners (its valence). So positions
  // are welded first (the cheap weld: a position's corners are near each other in the
  // file), then normals are compared only among the corners of each position.
  std::vector<Vec3> unit;
  ResizeFresh(unit, triangles);
  parallel::ForRanges(0, triangles, 16384, [&](size_t lo, size_t hi) {
    for (size_t t = lo; t < hi; ++t) unit[t] = UnitNormal(facet(t));
  });
  std::vector<uint32_t> positionOf;
  ResizeFresh(positionOf, corners);
  const size_t positions = [&] {
    const std::vector<uint32_t> first = WeldCorners<3>(corners, positionKey, positionOf.data());
    parallel::ForRanges(0, first.size(), 16384, [&](size_t lo, size_t hi) {
      for (size_t v = lo; v < hi; ++v) {
        if (!Finite(Read3(corner(first[v])))) {
          noteBad(v);
          break;
        }
      }
    });
    failIfBad(first);
    return first.size();
  }();
  // The corners of each position, in corner order (a counting sort).
  std::vector<uint32_t> start(positions + 1, 0);
  for (size_t c = 0; c < corners; ++c) ++start[positionOf[c] + 1];
  for (size_t v = 0; v < positions; ++v) start[v + 1] += start[v];
  std::vector<uint32_t> members;
  ResizeFresh(members, corners);
  {
    std::vector<uint32_t> fill(start.begin(), start.end() - 1);
    for (size_t c = 0; c < corners; ++c) members[fill[positionOf[c]]++] = static_cast<uint32_t>(c);
  }
  positionOf = {};
  // Per position: its corners sorted by normal bits, then by corner; each run of equal
  // normals is one vertex, owned by the run's first corner. mesh.indices[c] holds c's
  // owner until the numbering below.
  parallel::ForRanges(0, positions, 4096, [&](size_t lo, size_t hi) {
    std::vector<std::array<uint32_t, 4>> keys;  // normal bits, corner
    for (size_t v = lo; v < hi; ++v) {
      keys.clear();
      for (uint32_t i = start[v]; i < start[v + 1]; ++i) {
        const Vec3 n = unit[members[i] / 3];
        keys.push_back({FoldedBits(n.x), FoldedBits(n.y), FoldedBits(n.z), members[i]});
      }
      std::sort(keys.begin(), keys.end());
      uint32_t owner = 0;
      for (size_t k = 0; k < keys.size(); ++k) {
        const bool sameNormal = k > 0 && keys[k][0] == keys[k - 1][0] &&
                                keys[k][1] == keys[k - 1][1] && keys[k][2] == keys[k - 1][2];
        if (!sameNormal) owner = keys[k][3];
        mesh.indices[keys[k][3]] = owner;
      }
    }
  });
  // Number the vertices in order of their first corner; every other corner takes its
  // owner's number (the owner comes earlier, so it is already numbered).
  std::vector<uint32_t> first;
  first.reserve(corners);
  AdviseHugePages(first.data(), corners * sizeof(uint32_t));
  for (size_t c = 0; c < corners; ++c) {
    const uint32_t o = mesh.indices[c];
    if (o == c) {
      mesh.indices[c] = static_cast<uint32_t>(first.size());
      first.push_back(static_cast<uint32_t>(c));
    } else {
      mesh.indices[c] = mesh.indices[o];
    }
  }
  members = {};
  start = {};
  ResizeFresh(mesh.positions, first.size());
  ResizeFresh(mesh.normals, first.size());
  parallel::ForRanges(0, first.size(), 16384, [&](size_t lo, size_t hi) {
    for (size_t v = lo; v < hi; ++v) {
      mesh.positions[v] = Position(corner(first[v]));
      mesh.normals[v] = unit[first[v] / 3];
    }
  });
  return mesh;
}

}  // namespace fastshade::detail
