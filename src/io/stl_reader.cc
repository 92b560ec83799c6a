// STL. Binary STL is an 80-byte header, a uint32 facet count and 50 bytes per facet
// (normal, three corners, a 16-bit attribute). assimp takes a file as binary only when its
// size matches the count exactly and otherwise tries ASCII, so a truncated binary file
// ends up as "cannot determine the representation", and an ASCII file cut short loads as a
// smaller model. So the precheck (PrecheckStl, at the end of this file) tells the two
// apart by the size and checks what assimp's ASCII reader trusts; assimp reads ASCII STL.
//
// A binary STL is read here, not by assimp (detail::LoadBinaryStl): assimp's read
// copies the file and makes a vertex and a normal array per corner and arrays per face,
// and our copies of its output come on top, most of it fresh memory whose page faults
// dominate the load of a big file (docs/PERFORMANCE.md). This reader streams the file in
// small blocks (StlFile) and welds straight from them, so the only large allocations are
// the output mesh and the weld's tables. For a file whose normals are computed,
// LoadModelWithAssimp gives the same mesh, bit for bit; for one with facet normals, the
// same corners (each corner's position and normal, bit for bit), each corner a vertex of
// its own (below). The tests hold the two to that, so the image does not depend on the
// reader.

#include <assimp/types.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <new>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fastshade/io.h"
#include "fastshade/mesh.h"
#include "geometry/weld.h"
#include "io/ai_vector.h"
#include "io/model_reader.h"
#include "io/reader_util.h"
#include "util/parallel.h"

namespace fastshade::detail {

namespace {

using io::Fail;

constexpr size_t kHeader = 84, kFacet = 50;

// The file, read by pread in blocks that stay in the cache, never mapped. A page of a
// mapped file costs a fault the first time the process touches it, even when it is in the
// page cache and mapped up front (MAP_POPULATE), and for a big file those faults cost more
// than the weld step that reads it; reading the whole file into fresh memory instead
// costs that memory's page faults (docs/PERFORMANCE.md). pread copies through the
// kernel's own mapping into a block that is reused, so neither cost arises.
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

bool FinitePosition(Vec3 p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

// What the assimp path does to a file normal: the identity normal matrix, then unit length
// (io/assimp_reader.cc, MergeInstances), with the same aiVector3D arithmetic.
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
  // weld (JoinIdenticalVertices on the assimp path) would be the dearest step of the load
  // and leave about three vertices per facet anyway. So every corner is a vertex of its own,
  // written in one parallel pass over the file, which also checks the normals. A vertex that
  // another reader would share only repeats that vertex's bits, so the image is the same (the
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
    // Two fresh arrays of 36 bytes a facet: each is faulted in (and zeroed by the kernel)
    // on a thread of its own, so that their page faults are taken in parallel.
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
      // Whole facets in a loop of their own, so that a corner's address needs no division
      // by 3 (a large share of this step); a piece may begin or end inside a facet.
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

namespace fastshade::io {

namespace {

// assimp's own test (STLLoader.cpp, IsAsciiSTL): "solid" after leading spaces, and no
// byte above 127 in the first 500.
bool LooksLikeAsciiStl(std::string_view head, uint64_t fileSize) {
  size_t i = 0;
  while (i < head.size() && (head[i] == ' ' || head[i] == '\t' || head[i] == '\r' ||
                             head[i] == '\n' || head[i] == '\f' || head[i] == '\v')) {
    ++i;
  }
  if (head.substr(i, 5) != "solid") return false;
  if (fileSize >= 500) {
    for (size_t k = i; k < std::min(head.size(), i + 500); ++k) {
      if (static_cast<unsigned char>(head[k]) > 127) return false;
    }
  }
  return true;
}

// assimp's ASCII STL reader parses the three numbers after 'vertex' and 'facet normal'
// with fast_atoreal_move, which throws on anything that does not begin like a number; the
// reader then leaks the mesh it was building (assimp 5.2.5; LeakSanitizer reports it),
// and the message is the next 30 bytes of the file with its line breaks as '?'. So
// every such line is read here first as assimp reads it: the keyword and one character,
// then three numbers, each after spaces or tabs and beginning with an optional sign and
// then a digit, a point and a digit, or nan or inf.
// `text` is one line of an ASCII STL (no line break), number `line`.
void CheckAsciiStlLine(const std::string& path, std::string_view text, size_t line) {
  auto isBlank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  auto isDigit = [](char c) { return c >= '0' && c <= '9'; };
  const size_t end = text.size();
  size_t p = 0;
  while (p < end && isBlank(text[p])) ++p;
  if (p == end || (text[p] != 'v' && text[p] != 'f')) return;  // most lines
  auto startsWith = [&](std::string_view word) { return text.substr(p, word.size()) == word; };
  const char* keyword = nullptr;
  // A keyword that ends its line is left to assimp (it would read the next line's numbers).
  if (startsWith("vertex") && p + 6 < end && isBlank(text[p + 6])) {
    keyword = "vertex";
    p += 7;
  } else if (startsWith("facet") && p + 5 < end && isBlank(text[p + 5])) {
    p += 6;
    while (p < end && isBlank(text[p])) ++p;
    if (startsWith("normal") && p + 6 < end) {
      keyword = "facet normal";
      p += 7;
    }
  }
  for (int k = 0; keyword != nullptr && k < 3; ++k) {
    while (p < end && isBlank(text[p])) ++p;
    if (!BeginsLikeNumber(text.substr(p))) {
      const std::string found = OneLine(text.substr(p, 30));
      Fail(path, "line " + Str(line) + ": '" + keyword + "' needs three numbers" +
                     (found.empty() ? std::string() : ", found '" + found + "'"));
    }
    // Past the number as fast_atoreal_move reads it: digits, a point and digits, an
    // exponent; or nan, or inf(inity).
    p += text[p] == '-' || text[p] == '+';
    auto lower = [&](size_t at) {
      return at < end ? std::tolower(static_cast<unsigned char>(text[at])) : 0;
    };
    if (lower(p) == 'n' || lower(p) == 'i') {
      const bool inf = lower(p) == 'i';
      p += 3;
      if (inf) {
        bool inity = true;
        for (size_t i = 0; i < 5; ++i) inity &= lower(p + i) == "inity"[i];
        if (inity) p += 5;
      }
    } else {
      auto digits = [&] {
        while (p < end && isDigit(text[p])) ++p;
      };
      digits();
      if (p < end && text[p] == '.') ++p, digits();
      if (p < end && (text[p] == 'e' || text[p] == 'E')) {
        ++p;
        if (p < end && (text[p] == '-' || text[p] == '+')) ++p;
        digits();
      }
    }
  }
}

// Every line of the file through CheckAsciiStlLine, read in 1 MiB blocks: a copy of the
// whole file would be as much fresh memory as the file, a large share of the load
// (docs/PERFORMANCE.md).
void CheckAsciiStlNumbers(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, "cannot read: " + std::string(std::strerror(errno)));
  constexpr size_t kBlock = size_t{1} << 20;
  std::string pending;
  std::vector<char> block(kBlock);
  size_t line = 1;
  for (;;) {
    in.read(block.data(), static_cast<std::streamsize>(kBlock));
    const auto got = static_cast<size_t>(in.gcount());
    pending.append(block.data(), got);
    const bool last = got < kBlock;
    size_t begin = 0;
    for (;;) {
      const size_t nl = pending.find('\n', begin);
      if (nl == std::string::npos) break;
      CheckAsciiStlLine(path, std::string_view(pending).substr(begin, nl - begin), line++);
      begin = nl + 1;
    }
    pending.erase(0, begin);
    if (last) break;
  }
  if (!pending.empty()) CheckAsciiStlLine(path, pending, line);
}

// A binary STL (its size matches its count) is left to detail::LoadBinaryStl, an ASCII one
// to assimp.
Prechecked PrecheckStl(const std::string& path, const LoadOptions& options) {
  const uint64_t size = std::filesystem::file_size(path);
  const std::string head = ReadBytes(path, 1024);
  if (size >= 84) {
    uint32_t count;
    std::memcpy(&count, head.data() + 80, 4);  // little-endian, as is every host we build on
    const uint64_t expected = 84 + 50 * uint64_t{count};
    if (expected == size) {
      if (count == 0) Fail(path, "contains no triangles");
      CheckTriangleBudget(path, count, options);
      return {[path, count, options] {
                return std::optional<Mesh>(detail::LoadBinaryStl(path, count, options));
              },
              MeshCheck::kValidByConstruction};
    }
    if (!LooksLikeAsciiStl(head, size)) {
      Fail(path, std::string(expected > size ? "truncated" : "malformed") +
                     " binary STL: header claims " + Str(count) + " triangles (" + Str(expected) +
                     " bytes), the file has " + Str(size) + " bytes");
    }
  } else if (!LooksLikeAsciiStl(head, size)) {
    Fail(path, "not an STL file: too small for a binary STL (" + Str(size) +
                   " bytes) and no ASCII 'solid' header");
  }
  // ASCII: the file must end with "endsolid [name]" (names are under 1 KiB in assimp),
  // otherwise it was cut short and assimp would quietly load the facets before the cut.
  std::ifstream in(path, std::ios::binary);
  const uint64_t tailSize = std::min<uint64_t>(size, 2048);
  in.seekg(static_cast<std::streamoff>(size - tailSize));
  std::string tail(tailSize, '\0');
  in.read(tail.data(), static_cast<std::streamsize>(tailSize));
  const size_t at = tail.rfind("endsolid");
  if (at == std::string::npos) Fail(path, "truncated ASCII STL: no 'endsolid' at the end");
  // Nothing but the optional name may follow "endsolid" on its line.
  const size_t lineEnd = tail.find('\n', at);
  if (lineEnd != std::string::npos &&
      tail.find_first_not_of(" \t\r\n\f\v", lineEnd) != std::string::npos) {
    Fail(path, "truncated ASCII STL: no 'endsolid' at the end");
  }
  CheckAsciiStlNumbers(path);
  return {};
}

constexpr std::string_view kStlExtensions[] = {".stl"};

}  // namespace

constinit const ModelReader kStlReader = {kStlExtensions, PrecheckStl};

}  // namespace fastshade::io
