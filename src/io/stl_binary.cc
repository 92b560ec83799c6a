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

#include <assimp/types.h>
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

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

  // One pass over the file: the first non-finite corner (the error assimp's path reports,
  // CheckRawScene), and whether every facet normal is usable (finite, non-zero; otherwise,
  // e.g. the all-zero normals many writers emit, the mesh gets computed normals).
  std::atomic<size_t> firstBad{SIZE_MAX};
  std::atomic<bool> normalsUsable{true};
  tbb::parallel_for(tbb::blocked_range<size_t>(0, triangles, 16384),
                    [&](const tbb::blocked_range<size_t>& range) {
    bool usable = normalsUsable.load(std::memory_order_relaxed);
    for (size_t t = range.begin(); t < range.end(); ++t) {
      const unsigned char* f = facet(t);
      if (usable) {
        const aiVector3D n = Read3(f);
        usable = Finite(n) && n.SquareLength() > 1e-24f;
      }
      for (size_t k = 0; k < 3; ++k) {
        if (!Finite(Read3(f + 12 + 12 * k))) {
          size_t seen = firstBad.load();
          const size_t c = 3 * t + k;
          while (c < seen && !firstBad.compare_exchange_weak(seen, c)) {
          }
          break;
        }
      }
    }
    if (!usable) normalsUsable.store(false, std::memory_order_relaxed);
  });
  if (firstBad.load() != SIZE_MAX) {
    const size_t c = firstBad.load();
    Fail(path, "vertex with non-finite coordinates " + Format3(Read3(facet(c / 3) + 12 + 12 * (c % 3))));
  }

  Mesh mesh;
  mesh.indices.resize(corners);
  auto corner = [&](size_t c) { return facet(c / 3) + 12 + 12 * (c % 3); };
  if (normalsUsable.load()) {
    // File normals: one vertex per distinct (position, normal), as JoinIdenticalVertices.
    const std::vector<uint32_t> first = WeldCorners<6>(
        corners,
        [&](size_t c) {
          const Vec3 p = Position(corner(c));
          const Vec3 n = UnitNormal(facet(c / 3));
          return WeldKey<6>{FoldedBits(p.x), FoldedBits(p.y), FoldedBits(p.z),
                            FoldedBits(n.x), FoldedBits(n.y), FoldedBits(n.z)};
        },
        mesh.indices.data(), /*chunks=*/0, /*expectedVertices=*/corners * 2 / 3);
    mesh.positions.resize(first.size());
    mesh.normals.resize(first.size());
    tbb::parallel_for(size_t{0}, first.size(), [&](size_t v) {
      mesh.positions[v] = Position(corner(first[v]));
      mesh.normals[v] = UnitNormal(facet(first[v] / 3));
    });
  } else {
    // Computed normals: weld by position, then smooth (ComputeSmoothNormals' own steps).
    const std::vector<uint32_t> first = WeldCorners<3>(
        corners,
        [&](size_t c) {
          const Vec3 p = Position(corner(c));
          return WeldKey<3>{FoldedBits(p.x), FoldedBits(p.y), FoldedBits(p.z)};
        },
        mesh.indices.data());
    mesh.positions.resize(first.size());
    tbb::parallel_for(size_t{0}, first.size(),
                      [&](size_t v) { mesh.positions[v] = Position(corner(first[v])); });
    SmoothNormalsOfWelded(mesh, options.crease_angle_deg);
  }
  return mesh;
}

}  // namespace fastshade::detail
