// OBJ. It is free-form text with no counts, so a cut-off file is only visible in its last
// line; assimp turns a face cut to two vertices into a line (which we would then drop)
// and random bytes into an empty scene.
//
// Most files are read by the parallel reader (LoadObjParallel, in the middle of this
// file): assimp's OBJ importer takes longer than the whole render even for small files,
// and a serial parse of a big file takes several times the render. It takes only what
// it reproduces bit for bit (the "plain" files below) and checks as it parses.
//
// Every other file, broken ones included, goes through the serial precheck
// (PrecheckObjSerial, at the end of this file), as all of them did before the parallel
// reader: it checks that the file is text and that every v/vn/f line is complete, counts
// triangles for the budget, and words the errors; it tells whether the file is plain
// enough for the tinyobjloader reader, and what only assimp reads as the assimp path
// would (line continuations, comments after data, polygons of more than 4 corners,
// repeated object or group names, coordinates that are not three plain finite decimals
// such as "nan") goes to assimp.
//
// Both of our readers build the mesh as the assimp path builds it (io/assimp_reader.cc,
// MergeInstances): the corners of every triangle in file order, positions through the
// identity node transform, file normals through its inverse transpose and to unit length,
// then the same welds (by position and normal, or by position with computed smooth
// normals). The tests hold the three to the same mesh (tests/test_loaders.cc,
// tests/test_obj_reader.cc).

// assimp's number parser is header-only but for one call: a warning to assimp's logger on
// an integer part that overflows 64 bits. The library does not link assimp (its importers
// are a module, io/importers.h), and assimp's own import logs to its NullLogger, since no
// DefaultLogger is ever created: so the warning is dropped here, changing nothing.
#include <assimp/DefaultLogger.hpp>
#undef ASSIMP_LOG_WARN
#define ASSIMP_LOG_WARN(...) ((void)0)
#include <assimp/fast_atof.h>
#include <assimp/types.h>  // aiVector3D and the matrices, with their inline operators
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <tiny_obj_loader.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <atomic>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <istream>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <streambuf>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "fastshade/io.h"
#include "fastshade/mesh.h"
#include "io/ai_vector.h"
#include "io/model_reader.h"
#include "io/reader_util.h"
#include "util/fresh_memory.h"
#include "util/parallel.h"

namespace fastshade::detail {

namespace {

// The file's bytes as a stream, without a copy.
class MemoryBuf : public std::streambuf {
 public:
  explicit MemoryBuf(const std::string& data) {
    char* p = const_cast<char*>(data.data());
    setg(p, p, p + data.size());
  }
};

// assimp's TriangulateProcess for a quad: fan from the concave corner if there is one,
// else from corner 0. The same aiVector3D arithmetic, so the same choice.
unsigned QuadStart(const aiVector3D* const corner[4]) {
  for (unsigned i = 0; i < 4; ++i) {
    const aiVector3D& v0 = *corner[(i + 3) % 4];
    const aiVector3D& v1 = *corner[(i + 2) % 4];
    const aiVector3D& v2 = *corner[(i + 1) % 4];
    const aiVector3D& v = *corner[i];
    aiVector3D left = v0 - v, diag = v1 - v, right = v2 - v;
    left.Normalize();
    diag.Normalize();
    right.Normalize();
    const float angle = std::acos(left * diag) + std::acos(right * diag);
    if (angle > AI_MATH_PI_F) return i;
  }
  return 0;
}

// What assimp's number parser throws on a malformed number (its own DeadlyImportError is
// not exported by the shared library); the precheck lets only well-formed ones through.
struct NumberError : std::runtime_error {
  template <class... Args>
  explicit NumberError(Args&&...) : std::runtime_error("malformed number") {}
};

// The x, y, z of every "v" and "vn" line, read with assimp's own number parser (what its
// OBJ importer calls): tinyobjloader rounds some decimals to the neighbouring float
// (assimp's parse is not correctly rounded either, differently), and the same floats as
// the assimp path mean the same mesh and the same image whichever reader ran. The
// precheck has seen exactly three finite decimals on each such line.
void ReadCoordinates(const std::string& data, std::vector<float>* v, std::vector<float>* vn) {
  const char* p = data.c_str();
  const char* const end = p + data.size();
  auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; };
  while (p < end) {
    const char* eol = static_cast<const char*>(std::memchr(p, '\n', static_cast<size_t>(end - p)));
    if (eol == nullptr) eol = end;
    while (p < eol && blank(*p)) ++p;
    std::vector<float>* out = nullptr;
    if (eol - p > 1 && p[0] == 'v' && blank(p[1])) {
      out = v, p += 1;
    } else if (eol - p > 2 && p[0] == 'v' && p[1] == 'n' && blank(p[2])) {
      out = vn, p += 2;
    }
    for (int k = 0; out != nullptr && k < 3; ++k) {
      while (p < eol && blank(*p)) ++p;
      float value = 0.0f;
      p = Assimp::fast_atoreal_move<float, NumberError>(p, value);
      out->push_back(value);
    }
    p = eol + 1;
  }
}

// A file without normals as the assimp path reads it: every corner to ComputeSmoothNormals,
// which welds by position in corner order (unused vertices drop out).
Mesh WithComputedNormals(std::vector<Vec3> positions, std::vector<uint32_t> vertexOf, const LoadOptions& options) {
  Mesh mesh;
  mesh.positions = std::move(positions);
  mesh.indices = std::move(vertexOf);
  ComputeSmoothNormals(mesh, options.crease_angle_deg);
  return mesh;
}

}  // namespace

std::optional<Mesh> LoadObjWithTinyobj(const std::string& path, const std::string& data, const LoadOptions& options) {
  (void)path;
  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
  std::string warn, err;
  MemoryBuf buf(data);
  std::istream in(&buf);
  // No material reader: materials are not used, and no file beside the model is opened.
  // No triangulation: quads are split below as assimp splits them.
  if (!tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, &in, nullptr,
                        /*triangulate=*/false, /*default_vcols_fallback=*/false)) {
    return std::nullopt;
  }

  // tinyobjloader's structure (faces, indices) with assimp's numbers.
  std::vector<float> coords, normalCoords;
  coords.reserve(attrib.vertices.size());
  normalCoords.reserve(attrib.normals.size());
  try {
    ReadCoordinates(data, &coords, &normalCoords);
  } catch (const NumberError&) {
    return std::nullopt;
  }
  if (coords.size() != attrib.vertices.size() || normalCoords.size() != attrib.normals.size()) {
    return std::nullopt;
  }
  attrib.normals = std::move(normalCoords);
  const size_t vertexCount = coords.size() / 3;
  const size_t normalCount = attrib.normals.size() / 3;
  std::vector<aiVector3D> raw(vertexCount);
  for (size_t v = 0; v < vertexCount; ++v) {
    raw[v] = aiVector3D(coords[3 * v], coords[3 * v + 1], coords[3 * v + 2]);
    // The precheck saw finite decimals; a rounding to infinity at the float range's edge
    // is left to assimp's message.
    if (!Finite(raw[v])) return std::nullopt;
  }

  // Corners of the triangles in file order: vertex and normal index.
  std::vector<uint32_t> vertexOf, normalOf;
  size_t corners = 0;
  for (const tinyobj::shape_t& shape : shapes) corners += shape.mesh.indices.size();
  vertexOf.reserve(corners + corners / 2);
  normalOf.reserve(corners + corners / 2);
  bool anyNormal = false, allNormals = true;
  for (const tinyobj::shape_t& shape : shapes) {
    const tinyobj::index_t* index = shape.mesh.indices.data();
    const size_t available = shape.mesh.indices.size();
    size_t at = 0;
    for (const unsigned char count : shape.mesh.num_face_vertices) {
      if (count < 3 || count > 4 || at + count > available) return std::nullopt;
      for (unsigned k = 0; k < count; ++k) {
        const tinyobj::index_t& i = index[at + k];
        if (i.vertex_index < 0 || static_cast<size_t>(i.vertex_index) >= vertexCount) return std::nullopt;
        if (i.normal_index >= 0) {
          if (static_cast<size_t>(i.normal_index) >= normalCount) return std::nullopt;
          anyNormal = true;
        } else {
          allNormals = false;
        }
      }
      unsigned order[6] = {0, 1, 2, 0, 1, 2};
      unsigned triangles = 1;
      if (count == 4) {
        const aiVector3D* quad[4];
        for (unsigned k = 0; k < 4; ++k) quad[k] = &raw[static_cast<size_t>(index[at + k].vertex_index)];
        const unsigned s = QuadStart(quad);
        const unsigned split[6] = {s, (s + 1) % 4, (s + 2) % 4, s, (s + 2) % 4, (s + 3) % 4};
        std::copy(split, split + 6, order);
        triangles = 2;
      }
      for (unsigned k = 0; k < 3 * triangles; ++k) {
        const tinyobj::index_t& i = index[at + order[k]];
        vertexOf.push_back(static_cast<uint32_t>(i.vertex_index));
        normalOf.push_back(static_cast<uint32_t>(std::max(i.normal_index, 0)));
      }
      at += count;
    }
  }
  // Normals on some corners only: assimp decides per mesh (object and material), which
  // this reader does not model.
  if (vertexOf.empty() || (anyNormal && !allNormals)) return std::nullopt;
  if (vertexOf.size() / 3 > options.max_triangles) return std::nullopt;  // the precheck counted

  // OBJ nodes carry identity transforms; computed exactly as MergeInstances does.
  const aiMatrix4x4 transform;
  std::vector<Vec3> positions(vertexCount);
  for (size_t v = 0; v < vertexCount; ++v) {
    const aiVector3D p = transform * raw[v];
    positions[v] = Vec3(p.x, p.y, p.z);
  }

  if (!anyNormal) return WithComputedNormals(std::move(positions), std::move(vertexOf), options);

  // File normals: every one used must be finite and non-zero (UsableNormals), else the
  // assimp path computes them for that mesh.
  aiMatrix3x3 normalMatrix(transform);
  normalMatrix.Inverse().Transpose();
  std::vector<Vec3> unit(normalCount);
  std::vector<uint8_t> checked(normalCount, 0);
  for (const uint32_t n : normalOf) {
    if (checked[n]) continue;
    checked[n] = 1;
    aiVector3D v(attrib.normals[3 * n], attrib.normals[3 * n + 1], attrib.normals[3 * n + 2]);
    if (!Finite(v) || !(v.SquareLength() > 1e-24f)) return std::nullopt;
    v = normalMatrix * v;
    const float len = v.Length();
    v = len > 0.0f ? v / len : aiVector3D(0, 1, 0);
    unit[n] = Vec3(v.x, v.y, v.z);
  }
  // The assimp path's weld on the same corners.
  return io::JoinIdenticalVertices({positions, vertexOf, unit, normalOf});
}

// --- the parallel reader ------------------------------------------------------------------
//
// The file is cut at line starts into pieces that are read on every thread, twice: a
// first pass counts each piece's vertices, normals and triangles (and checks that it is
// text), which gives every piece where its vertices, normals and corners go in the
// mesh's arrays and the vertex and normal counts that resolve its relative indices; the
// second parses the piece straight into those arrays. Then the quads are split (they may
// name vertices further on) and the coordinates transformed, in parallel too. Nothing is
// allocated per piece: on these VMs fresh memory costs more to fault in than to fill
// (util/fresh_memory.h), so the arrays are the mesh's own, allocated once, advised for
// huge pages.
//
// It takes only what it reproduces exactly, the plain files of the tinyobjloader reader
// above (the same numbers, through assimp's parser; the same quad split; the same welds),
// and gives up (nullopt) on anything else, errors included: the serial precheck then
// words the error or hands the file to tinyobjloader or assimp as before, so that a file
// gives the same mesh or the same message whichever path runs.

namespace {

// The first corner of a quad's six slots until the quads are split: the slots hold the
// marker, the four corners as written, and one unused.
constexpr uint32_t kQuad = UINT32_MAX;

struct ObjPiece {
  const char* begin = nullptr;
  const char* end = nullptr;
  // From the first pass.
  size_t vertices = 0, normals = 0, triangles = 0;
  bool quads = false;
  // From the second.
  bool anyNormal = false, allNormals = true;
  std::vector<std::pair<char, std::string_view>> names;  // 'o' or 'g', in file order
  bool taken = true;                                     // false: something only the serial path handles
};

inline bool Blank(char c) { return c == ' ' || c == '\t'; }
inline bool Digit(char c) { return c >= '0' && c <= '9'; }

// The line at p: its end without the '\r' of a CRLF (le), the next line's start (returned).
inline const char* LineEnd(const char* p, const char* end, const char** le) {
  const char* eol = static_cast<const char*>(std::memchr(p, '\n', static_cast<size_t>(end - p)));
  if (eol == nullptr) eol = end;
  *le = eol > p && eol[-1] == '\r' ? eol - 1 : eol;
  return eol + 1;
}

// Skips blanks, then the word there; returns it.
inline std::string_view Word(const char*& p, const char* le) {
  while (p < le && Blank(*p)) ++p;
  const char* const start = p;
  while (p < le && !Blank(*p)) ++p;
  return {start, static_cast<size_t>(p - start)};
}

// The first pass: text only, with '\r' only before '\n' (tinyobjloader ends lines at a
// lone '\r', the precheck does not; vertical tabs and form feeds split words differently
// too), the counts, faces of 3 or 4 corners (assimp ear-clips the others).
void CountPiece(ObjPiece& piece) {
  // Without an early exit, so that the compiler vectorizes it; the '\r's after.
  unsigned bad = 0;
  for (const char* q = piece.begin; q < piece.end; ++q) {
    const auto c = static_cast<unsigned char>(*q);
    bad |= static_cast<unsigned>(c < 0x20) & (c != '\t') & (c != '\n') & (c != '\r');
  }
  for (const char* q = piece.begin; bad == 0 && q < piece.end; ++q) {
    q = static_cast<const char*>(std::memchr(q, '\r', static_cast<size_t>(piece.end - q)));
    if (q == nullptr) break;
    bad = q + 1 == piece.end || q[1] != '\n';
  }
  if (bad != 0) {
    piece.taken = false;
    return;
  }
  for (const char* p = piece.begin; p < piece.end;) {
    const char* le;
    const char* const next = LineEnd(p, piece.end, &le);
    const std::string_view word = Word(p, le);
    if (word == "v") {
      ++piece.vertices;
    } else if (word == "vn") {
      ++piece.normals;
    } else if (word == "f") {
      size_t corners = 0;
      while (!Word(p, le).empty()) ++corners;
      if (corners < 3 || corners > 4) {
        piece.taken = false;
        return;
      }
      piece.triangles += corners - 2;
      piece.quads |= corners == 4;
    }
    p = next;
  }
}

// One coordinate: an optional minus, digits with an optional point (or a point and
// digits), an optional exponent of up to 3 digits, then a blank or the line's end; a
// subset of what the serial precheck calls a plain number, without the integer overflows
// where assimp's parser warns. The value is assimp's, computed as its fast_atoreal_move
// computes it (what ReadCoordinates above calls) in the same pass as the check: the
// integer part as a float, plus the first 15 digits of the fraction scaled in double and
// rounded to float, times powf(10, exponent).
inline bool ParseCoordinate(const char*& p, const char* le, float* out) {
  const char* q = p;
  const bool negative = q < le && *q == '-';
  q += negative;
  const char* const digits = q;
  uint64_t whole = 0;
  while (q < le && Digit(*q)) whole = whole * 10 + static_cast<uint64_t>(*q++ - '0');
  const auto intDigits = static_cast<size_t>(q - digits);
  if (intDigits > 18) return false;
  float f = static_cast<float>(whole);
  bool fraction = false;
  if (q < le && *q == '.') {
    ++q;
    uint64_t frac = 0;
    unsigned used = 0;
    for (; q < le && Digit(*q); ++q) {
      if (used < 15) frac = frac * 10 + static_cast<uint64_t>(*q - '0'), ++used;
    }
    if (used > 0) {
      fraction = true;
      f += static_cast<float>(static_cast<double>(frac) * Assimp::fast_atof_table[used]);
    }
  }
  if (intDigits == 0 && !fraction) return false;
  if (q < le && (*q == 'e' || *q == 'E')) {
    ++q;
    const bool down = q < le && *q == '-';
    if (q < le && (*q == '-' || *q == '+')) ++q;
    const char* const exp = q;
    uint64_t e = 0;
    while (q < le && Digit(*q)) e = e * 10 + static_cast<uint64_t>(*q++ - '0');
    if (q == exp || q - exp > 3) return false;
    float power = static_cast<float>(e);
    if (down) power = -power;
    f *= std::pow(static_cast<float>(10.0), power);
  }
  if (q < le && !Blank(*q)) return false;
  if (negative) f = -f;
  if (!std::isfinite(f)) return false;
  *out = f;
  p = q;
  return true;
}

// One index of a face corner, 0-based: an optional minus and 1 to 10 digits, not zero;
// a negative one counts back from `before` (the count so far), and the result must lie
// in [0, count).
inline bool ParseIndex(const char*& p, const char* le, size_t before, size_t count, uint32_t* out) {
  const bool negative = p < le && *p == '-';
  const char* q = p + negative;
  const char* digits = q;
  int64_t value = 0;
  while (q < le && Digit(*q) && q - digits < 11) value = value * 10 + (*q++ - '0');
  if (q == digits || q - digits > 10 || value == 0) return false;
  const int64_t index = negative ? static_cast<int64_t>(before) - value : value - 1;
  if (index < 0 || index >= static_cast<int64_t>(count)) return false;
  *out = static_cast<uint32_t>(index);
  p = q;
  return true;
}

// A texture coordinate index, unused but checked as tinyobjloader checks it (not zero).
inline bool SkipIndex(const char*& p, const char* le) {
  const char* q = p + (p < le && *p == '-');
  const char* digits = q;
  bool nonZero = false;
  while (q < le && Digit(*q)) nonZero |= *q++ != '0';
  if (q == digits || q - digits > 10 || !nonZero) return false;
  p = q;
  return true;
}

// Where the second pass writes a piece: the mesh's arrays at the piece's offsets.
struct ObjOutput {
  Vec3* positions;  // the file's coordinates until the transform
  Vec3* normals;    // likewise
  uint32_t* vertexOf;
  uint32_t* normalOf;  // null when the file has no normals
  size_t vertexCount, normalCount;
};

void ParsePiece(ObjPiece& piece, size_t firstV, size_t firstN, size_t firstCorner, const ObjOutput& out) {
  auto give_up = [&] { piece.taken = false; };
  size_t v = firstV, n = firstN, corner = firstCorner;
  for (const char* p = piece.begin; p < piece.end;) {
    const char* le;
    const char* const next = LineEnd(p, piece.end, &le);
    while (p < le && Blank(*p)) ++p;
    if (p == le || *p == '#') {
      p = next;
      continue;
    }
    const std::string_view word = Word(p, le);
    if (word == "v" || word == "vn") {
      float xyz[3];
      for (float& c : xyz) {
        while (p < le && Blank(*p)) ++p;
        if (!ParseCoordinate(p, le, &c)) return give_up();
      }
      while (p < le && Blank(*p)) ++p;
      if (p != le) return give_up();  // a fourth coordinate, a comment
      (word.size() == 1 ? out.positions[v++] : out.normals[n++]) = Vec3(xyz[0], xyz[1], xyz[2]);
    } else if (word == "f") {
      uint32_t vi[4], ni[4];
      unsigned count = 0;
      for (;;) {
        while (p < le && Blank(*p)) ++p;
        if (p == le) break;
        // The first pass counted 3 or 4 words on this line.
        bool normal = false;
        if (!ParseIndex(p, le, v, out.vertexCount, &vi[count])) return give_up();
        if (p < le && *p == '/') {
          ++p;
          const bool texcoord = p < le && *p != '/';
          if (texcoord && !SkipIndex(p, le)) return give_up();
          if (p < le && *p == '/') {
            ++p;
            if (!ParseIndex(p, le, n, out.normalCount, &ni[count])) return give_up();
            normal = true;
          } else if (!texcoord) {
            return give_up();  // "1/"
          }
        }
        if (p < le && !Blank(*p)) return give_up();
        if (normal) {
          piece.anyNormal = true;
        } else {
          piece.allNormals = false;
          ni[count] = 0;
        }
        ++count;
      }
      if (count == 3) {
        std::copy(vi, vi + 3, out.vertexOf + corner);
        if (out.normalOf != nullptr) std::copy(ni, ni + 3, out.normalOf + corner);
        corner += 3;
      } else {
        out.vertexOf[corner] = kQuad;
        std::copy(vi, vi + 4, out.vertexOf + corner + 1);
        if (out.normalOf != nullptr) std::copy(ni, ni + 4, out.normalOf + corner + 1);
        corner += 6;
      }
    } else if (word == "o" || word == "g" || word == "vt" || word == "s" || word == "usemtl" || word == "mtllib") {
      // No place in the mesh for texture coordinates or smoothing groups; a file whose
      // material library is there never gets here (HasMaterialLibrary); the object and
      // group names only decide whether the file is plain.
      const char* const rest = p;
      if (std::memchr(rest, '#', static_cast<size_t>(le - rest)) != nullptr) return give_up();
      const char* last = le;
      while (last > rest && last[-1] == ' ') --last;
      if (last > rest && last[-1] == '\\') return give_up();  // a continued line
      if (word == "o" || word == "g") {
        piece.names.emplace_back(word[0], Word(p, le));
        if (!Word(p, le).empty()) return give_up();  // several names
      }
    } else {
      return give_up();  // lines, points, free-form geometry, anything unknown
    }
    p = next;
  }
  // The two passes agree on every line they both take; defensive.
  if (v != firstV + piece.vertices || n != firstN + piece.normals || corner != firstCorner + 3 * piece.triangles) {
    give_up();
  }
}

}  // namespace

std::optional<Mesh> LoadObjParallel(std::string_view text, const LoadOptions& options) {
  // Pieces of about 512 KiB, each starting at a line start.
  constexpr size_t kPieceBytes = size_t{1} << 19;
  const char* const begin = text.data();
  const char* const end = begin + text.size();
  std::vector<ObjPiece> pieces;
  for (const char* p = begin; p < end;) {
    const char* cut = p + std::min(kPieceBytes, static_cast<size_t>(end - p));
    if (cut < end) {
      const void* nl = std::memchr(cut, '\n', static_cast<size_t>(end - cut));
      cut = nl == nullptr ? end : static_cast<const char*>(nl) + 1;
    }
    pieces.emplace_back();
    pieces.back().begin = p;
    pieces.back().end = cut;
    p = cut;
  }
  const size_t n = pieces.size();
  std::atomic<bool> taken = true;
  auto eachPiece = [&](auto&& body) {
    parallel::ForRanges(0, n, 1, [&](size_t lo, size_t hi) {
      for (size_t i = lo; i < hi && taken.load(std::memory_order_relaxed); ++i) {
        body(i);
        if (!pieces[i].taken) taken = false;
      }
    });
  };
  eachPiece([&](size_t i) { CountPiece(pieces[i]); });
  if (!taken) return std::nullopt;

  // Where each piece's vertices, normals and corners start.
  std::vector<size_t> firstV(n + 1, 0), firstN(n + 1, 0), firstCorner(n + 1, 0);
  bool quads = false;
  for (size_t i = 0; i < n; ++i) {
    firstV[i + 1] = firstV[i] + pieces[i].vertices;
    firstN[i + 1] = firstN[i] + pieces[i].normals;
    firstCorner[i + 1] = firstCorner[i] + 3 * pieces[i].triangles;
    quads |= pieces[i].quads;
  }
  const size_t vertexCount = firstV[n], normalCount = firstN[n], corners = firstCorner[n];
  // No triangles or over the budget: the serial path's messages. The indices must leave
  // kQuad free.
  if (corners == 0 || corners / 3 > options.max_triangles || vertexCount >= kQuad || normalCount >= kQuad ||
      corners >= kQuad) {
    return std::nullopt;
  }

  std::vector<Vec3> positions, normals;
  std::vector<uint32_t> vertexOf, normalOf;
  ResizeFresh(positions, vertexCount);
  ResizeFresh(normals, normalCount);
  ResizeFresh(vertexOf, corners);
  if (normalCount > 0) ResizeFresh(normalOf, corners);
  const ObjOutput out{positions.data(), normals.data(), vertexOf.data(), normalCount > 0 ? normalOf.data() : nullptr,
                      vertexCount,      normalCount};
  eachPiece([&](size_t i) { ParsePiece(pieces[i], firstV[i], firstN[i], firstCorner[i], out); });
  if (!taken) return std::nullopt;

  bool anyNormal = false, allNormals = true;
  std::set<std::string_view> objectNames, groupNames;
  for (const ObjPiece& piece : pieces) {
    anyNormal |= piece.anyNormal;
    allNormals &= piece.allNormals;
    // A repeated name merges meshes in assimp, which the plain path does not model.
    for (const auto& [kind, name] : piece.names) {
      if (!(kind == 'o' ? objectNames : groupNames).insert(name).second) return std::nullopt;
    }
  }
  // Normals on some corners only: assimp decides per mesh.
  if (anyNormal && !allNormals) return std::nullopt;

  // The file normals to unit length as the tinyobjloader reader does them, every one
  // here; an unusable one fails the file only where a corner uses it (below).
  const aiMatrix4x4 transform;
  aiMatrix3x3 normalMatrix(transform);
  normalMatrix.Inverse().Transpose();
  std::vector<uint8_t> unusable(anyNormal ? normalCount : 0, 0);
  if (anyNormal) {
    parallel::ForRanges(0, normalCount, size_t{1} << 15, [&](size_t lo, size_t hi) {
      for (size_t k = lo; k < hi; ++k) {
        aiVector3D v(normals[k].x, normals[k].y, normals[k].z);
        if (!Finite(v) || !(v.SquareLength() > 1e-24f)) {
          unusable[k] = 1;
          continue;
        }
        v = normalMatrix * v;
        const float len = v.Length();
        v = len > 0.0f ? v / len : aiVector3D(0, 1, 0);
        normals[k] = Vec3(v.x, v.y, v.z);
      }
    });
  }

  // The quads split as assimp splits them, on the file's coordinates; the normals used
  // checked.
  eachPiece([&](size_t i) {
    for (size_t c = firstCorner[i]; c < firstCorner[i + 1];) {
      if (quads && vertexOf[c] == kQuad) {
        uint32_t q[4], qn[4] = {0, 0, 0, 0};
        std::copy(&vertexOf[c + 1], &vertexOf[c + 5], q);
        if (anyNormal) std::copy(&normalOf[c + 1], &normalOf[c + 5], qn);
        aiVector3D corner[4];
        for (unsigned k = 0; k < 4; ++k)
          corner[k] = aiVector3D(positions[q[k]].x, positions[q[k]].y, positions[q[k]].z);
        const aiVector3D* quad[4] = {&corner[0], &corner[1], &corner[2], &corner[3]};
        const unsigned s = QuadStart(quad);
        const unsigned split[6] = {s, (s + 1) % 4, (s + 2) % 4, s, (s + 2) % 4, (s + 3) % 4};
        for (unsigned k = 0; k < 6; ++k) {
          vertexOf[c + k] = q[split[k]];
          if (anyNormal) normalOf[c + k] = qn[split[k]];
        }
        c += 6;
      } else {
        c += 3;
      }
    }
    if (anyNormal) {
      for (size_t c = firstCorner[i]; c < firstCorner[i + 1]; ++c) {
        if (unusable[normalOf[c]]) pieces[i].taken = false;  // assimp computes them
      }
    }
  });
  if (!taken) return std::nullopt;

  // The positions through the identity node transform, as MergeInstances computes them
  // (1 * -0 + 0 is +0).
  parallel::ForRanges(0, vertexCount, size_t{1} << 15, [&](size_t lo, size_t hi) {
    for (size_t k = lo; k < hi; ++k) {
      const aiVector3D p = transform * aiVector3D(positions[k].x, positions[k].y, positions[k].z);
      positions[k] = Vec3(p.x, p.y, p.z);
    }
  });
  pieces = {};

  if (!anyNormal) return WithComputedNormals(std::move(positions), std::move(vertexOf), options);
  return io::JoinIdenticalVertices({positions, vertexOf, normals, normalOf});
}

}  // namespace fastshade::detail

namespace fastshade::io {

namespace {

// A coordinate token the tinyobjloader reader takes: a finite float, the whole token.
bool PlainNumber(std::string_view token) {
  float value;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  return ec == std::errc() && end == token.data() + token.size() && std::isfinite(value);
}

// An index part of a face token: empty, or digits with an optional minus.
bool PlainIndex(std::string_view part) {
  if (!part.empty() && part[0] == '-') part.remove_prefix(1);
  return std::all_of(part.begin(), part.end(), [](char c) { return c >= '0' && c <= '9'; });
}

}  // namespace

namespace {

// Whether a "mtllib" line of the OBJ text names a file that is there, beside the OBJ or
// under its directory (the names are relative; a name may hold spaces, and one line may
// list several files): such a file goes to assimp, which reads the library, so that its
// materials' colours are drawn (docs/scene-format.md, "Materials from model files"). A
// scan for the word, at memchr speed: most files have one such line near the top.
bool HasMaterialLibrary(const std::string& path, std::string_view text) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(path).parent_path();
  for (size_t at = text.find("mtllib"); at != std::string_view::npos; at = text.find("mtllib", at + 6)) {
    if (at > 0 && text[at - 1] != '\n') continue;
    size_t end = text.find('\n', at);
    if (end == std::string_view::npos) end = text.size();
    std::string_view rest = text.substr(at + 6, end - at - 6);
    if (rest.empty() || (rest[0] != ' ' && rest[0] != '\t')) continue;
    while (!rest.empty() && (rest.back() == '\r' || rest.back() == ' ' || rest.back() == '\t')) rest.remove_suffix(1);
    while (!rest.empty() && (rest.front() == ' ' || rest.front() == '\t')) rest.remove_prefix(1);
    std::error_code ec;
    if (!rest.empty() && fs::is_regular_file(dir / std::string(rest), ec)) return true;
    for (size_t w = 0; w < rest.size();) {
      const size_t e = std::min(rest.find_first_of(" \t", w), rest.size());
      if (e > w && fs::is_regular_file(dir / std::string(rest.substr(w, e - w)), ec)) return true;
      w = e + 1;
    }
  }
  return false;
}

}  // namespace

Prechecked PrecheckObjSerial(const std::string& path, std::string text, const LoadOptions& options) {
  // assimp reads the material library (its colours become the mesh's materials).
  const bool materials = HasMaterialLibrary(path, text);
  const std::string& data = text;
  bool plain = true;
  std::set<std::string, std::less<>> objectNames, groupNames;
  for (size_t i = 0; i < data.size(); ++i) {
    const auto c = static_cast<unsigned char>(data[i]);
    // Text has no control characters but tab, line feed, vtab, form feed and return.
    if (c < 0x09 || (c > 0x0d && c < 0x20)) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "not a text OBJ file (byte 0x%02x at offset %zu)", c, i);
      Fail(path, buf);
    }
  }
  uint64_t triangles = 0;
  uint64_t lineNo = 0;
  uint64_t vertices = 0;
  // The largest positive vertex index and its line: OBJ indices may point forward (the
  // count is only known at the end), negative ones count back from the current vertex.
  uint64_t maxIndex = 0, maxIndexLine = 0;
  size_t pos = 0;
  while (pos < data.size()) {
    ++lineNo;
    const uint64_t firstLine = lineNo;
    // A line ending in a backslash continues on the next one.
    std::string joined;
    std::string_view line;
    for (;;) {
      size_t eol = data.find('\n', pos);
      if (eol == std::string::npos) eol = data.size();
      std::string_view part(data.data() + pos, eol - pos);
      pos = eol + 1;
      while (!part.empty() && (part.back() == '\r' || part.back() == ' ')) part.remove_suffix(1);
      if (!part.empty() && part.back() == '\\' && pos < data.size()) {
        plain = false;
        part.remove_suffix(1);
        joined.append(part).push_back(' ');
        ++lineNo;
        continue;
      }
      if (!joined.empty()) {
        joined.append(part);
        line = joined;
      } else {
        line = part;
      }
      break;
    }
    const size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    const auto words = SplitWords(line);
    if (words.empty()) continue;
    if (hash != std::string_view::npos) plain = false;
    if (words[0] == "o" || words[0] == "g") {
      auto& names = words[0] == "o" ? objectNames : groupNames;
      const std::string_view name = words.size() > 1 ? words[1] : std::string_view();
      if (words.size() > 2 || !names.emplace(name).second) plain = false;
    }
    const size_t args = words.size() - 1;
    const std::string where = "line " + Str(firstLine) + ": ";
    if ((words[0] == "v" || words[0] == "vn") && args < 3) {
      Fail(path, where + (words[0] == "v" ? "vertex" : "normal") + " with only " + Str(args) +
                     " coordinates (truncated file?)");
    }
    if (words[0] == "v") ++vertices;
    if (plain && (words[0] == "v" || words[0] == "vn")) {
      // Exactly x, y, z: assimp divides by a fourth (w) coordinate, tinyobjloader does not.
      plain = args == 3;
      for (size_t k = 1; k <= 3 && plain; ++k) plain = PlainNumber(words[k]);
    }
    if (words[0] == "f") {
      if (args < 3) {
        Fail(path, where + "face with only " + Str(args) + " vertices (truncated file?)");
      }
      // Before tinyobjloader or assimp triangulate it (assimp's ear clipping is quadratic
      // in the corners): the same limit as PLY's faces.
      if (args > options.max_face_vertices) {
        Fail(path, where + "face has " + Str(args) + " corners, more than the limit of " +
                       Str(options.max_face_vertices) + " per face (--max-face-vertices)");
      }
      triangles += args - 2;
      if (args > 4) plain = false;
      for (size_t k = 1; k < words.size() && plain; ++k) {
        const std::string_view w = words[k];
        const size_t slash1 = w.find('/');
        const size_t slash2 = slash1 == std::string_view::npos ? slash1 : w.find('/', slash1 + 1);
        if (slash2 != std::string_view::npos && w.find('/', slash2 + 1) != std::string_view::npos) {
          plain = false;
        } else if (slash1 != std::string_view::npos) {
          plain = PlainIndex(w.substr(
                      slash1 + 1, slash2 == std::string_view::npos ? std::string_view::npos : slash2 - slash1 - 1)) &&
                  (slash2 == std::string_view::npos || PlainIndex(w.substr(slash2 + 1)));
        }
      }
      for (size_t k = 1; k < words.size(); ++k) {
        std::string_view token = words[k].substr(0, words[k].find('/'));
        const bool negative = !token.empty() && token[0] == '-';
        if (negative) token.remove_prefix(1);
        uint64_t index;
        if (!ParseUint(token, &index)) {
          Fail(path, where + "bad vertex index '" + OneLine(words[k]) + "'");
        }
        if (index == 0) Fail(path, where + "vertex index 0 (OBJ counts from 1)");
        if (negative && index > vertices) {
          Fail(path, where + "relative vertex index -" + Str(index) + " reaches before the " + "first vertex (" +
                         Str(vertices) + " so far)");
        }
        if (!negative && index > maxIndex) maxIndex = index, maxIndexLine = firstLine;
      }
    }
  }
  if (maxIndex > vertices) {
    Fail(path, "line " + Str(maxIndexLine) + ": face uses vertex " + Str(maxIndex) + " but the file has only " +
                   Str(vertices) + " vertices");
  }
  CheckTriangleBudget(path, triangles, options);
  if (!plain || materials) return {};
  return {[path, options, text = std::move(text)] { return detail::LoadObjWithTinyobj(path, text, options); }};
}

namespace {

// The file's bytes where the page cache holds them, mapped: a big file's text is the
// biggest array of the load, and reading it into fresh memory costs a page fault and a
// zeroed page per 4 KiB, more than the parse. Null (and the caller reads the file) where
// a map cannot be had, and for a file whose last byte is neither a line feed nor followed
// by the map's zero padding, since the parser reads one byte past a number. (A file cut
// shorter by another process while it is mapped raises SIGBUS on the pages it lost, where
// a read would have seen a torn file: a file rewritten under the loader is not defended
// against on either path.)
struct MappedText {
  const char* data = nullptr;
  size_t size = 0;
  MappedText(const MappedText&) = delete;
  MappedText& operator=(const MappedText&) = delete;
  explicit MappedText(const std::string& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return;
    struct stat st;
    const long page = ::sysconf(_SC_PAGESIZE);
    if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0 && page > 0) {
      const auto bytes = static_cast<size_t>(st.st_size);
      void* p = ::mmap(nullptr, bytes, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
      if (p != MAP_FAILED) {
        data = static_cast<const char*>(p);
        size = bytes;
        if (bytes % static_cast<size_t>(page) == 0 && data[bytes - 1] != '\n') Unmap();
      }
    }
    ::close(fd);
  }
  ~MappedText() { Unmap(); }
  void Unmap() {
    if (data != nullptr) ::munmap(const_cast<char*>(data), size);
    data = nullptr;
    size = 0;
  }
};

constexpr std::string_view kBom = "\xEF\xBB\xBF";

Prechecked PrecheckObj(const std::string& path, const LoadOptions& options) {
  std::string text;
  std::string_view view;
  std::optional<Mesh> mesh;
  // UTF-16 (a Windows editor's "Unicode"), decoded to UTF-8 for both readers; the
  // byte-order-mark check reads two bytes, every other file is mapped as it is.
  const std::string head = ReadBytes(path, 2);
  if (head == "\xFF\xFE" || head == "\xFE\xFF") {
    text = *DecodeMarkedText(path);
    if (!HasMaterialLibrary(path, text)) mesh = detail::LoadObjParallel(text, options);
  } else {
    const MappedText mapped(path);
    if (mapped.data != nullptr) {
      view = std::string_view(mapped.data, mapped.size);
    } else {
      text = ReadBytes(path);
      view = text;
    }
    // A UTF-8 byte order mark (Windows editors write one) is not part of the first line.
    if (view.starts_with(kBom)) view.remove_prefix(kBom.size());
    // The parallel reader checks as it parses; whatever it does not take, a broken file
    // included, goes through the serial precheck, which words the errors and picks
    // tinyobjloader or assimp as before.
    if (!HasMaterialLibrary(path, view)) mesh = detail::LoadObjParallel(view, options);
    if (!mesh) text = std::string(view);  // the map goes; the serial path keeps its text
  }
  if (mesh) {
    auto shared = std::make_shared<Mesh>(std::move(*mesh));
    return {[shared]() -> std::optional<Mesh> { return std::move(*shared); }, MeshCheck::kValidByConstruction};
  }
  return PrecheckObjSerial(path, std::move(text), options);
}

constexpr std::string_view kObjExtensions[] = {".obj"};

}  // namespace

constinit const ModelReader kObjReader = {kObjExtensions, PrecheckObj};

}  // namespace fastshade::io

namespace fastshade::detail {

Mesh LoadObjSerial(const std::string& path, const LoadOptions& options) {
  const std::string head = io::ReadBytes(path, 2);
  const bool utf16 = head == "\xFF\xFE" || head == "\xFE\xFF";
  io::Prechecked prechecked =
      io::PrecheckObjSerial(path, utf16 ? *io::DecodeMarkedText(path) : io::ReadBytes(path), options);
  std::optional<Mesh> mesh;
  if (prechecked.readDirectly) mesh = prechecked.readDirectly();
  if (!mesh) mesh = io::ReadWithAssimp(path, options);
  ValidateMesh(*mesh, path);
  return std::move(*mesh);
}

}  // namespace fastshade::detail
