// LoadModel: assimp does the parsing (binary STL excepted: io/stl_binary.cc reads it
// directly, see there for why); this file guards it. assimp trusts counts in file
// headers (a PLY claiming 10^9 vertices makes it allocate for all of them), accepts some
// truncated or garbage files as valid-but-smaller models, and reports some problems only
// as structural validation failures. So before assimp sees a file we check the cheap,
// format-level facts ourselves (size against header counts, text-ness, complete last
// lines), and after it we check the scene (indices, finite numbers, triangle budget).

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <array>
#include <assimp/Importer.hpp>
#include <bit>
#include <cctype>
#include <charconv>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "fastshade/error.h"
#include "fastshade/io.h"
#include "fastshade/mesh.h"
#include "io/ai_vector.h"
#include "io/obj_reader.h"
#include "io/reader_util.h"
#include "io/stl_binary.h"

namespace fastshade {

namespace {

using io::BeginsLikeNumber;
using io::CheckTriangleBudget;
using io::Fail;
using io::OneLine;
using io::ParseUint;
using io::ReadBytes;
using io::SplitWords;
using io::Str;

// assimp's number parser reports the rest of the file: 'Cannot parse string "<text, its
// line breaks as ?>" as a real number: does not start with digit ...'. That is one line
// naming what stood where a number was expected.
std::string ExplainAssimpError(const std::string& why) {
  constexpr std::string_view kHead = "Cannot parse string \"";
  if (why.rfind(kHead, 0) != 0) return why;
  std::string_view rest = std::string_view(why).substr(kHead.size());
  while (!rest.empty() && (rest.front() == '?' || rest.front() == ' ')) rest.remove_prefix(1);
  const size_t end = std::min(rest.find_first_of("?\""), size_t{40});
  const std::string found(rest.substr(0, std::min(end, rest.size())));
  return "malformed file: a number was expected where it has '" + found + "'";
}

enum class Format { kObj, kPly, kStl, kGltf, kGlb };

std::optional<Format> FormatOf(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".obj") return Format::kObj;
  if (ext == ".ply") return Format::kPly;
  if (ext == ".stl") return Format::kStl;
  if (ext == ".gltf") return Format::kGltf;
  if (ext == ".glb") return Format::kGlb;
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------
// STL. Binary STL is an 80-byte header, a uint32 triangle count and 50 bytes per triangle;
// assimp takes a file as binary only when its size matches the count exactly and
// otherwise tries ASCII, so a truncated binary file ends up as "cannot determine the
// representation", and an ASCII file cut short loads as a smaller model.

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
// reader then leaks the mesh it was building (assimp 5.2.5: LeakSanitizer in the ASan
// run), and the message is the next 30 bytes of the file with its line breaks as '?'. So
// every such line is read here first as assimp reads it: the keyword and one character,
// then three numbers, each after spaces or tabs and beginning with an optional sign and
// then a digit, a point and a digit, or nan or inf.
// One line of an ASCII STL (no line break), number `line`.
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

// Every line of the file through CheckAsciiStlLine, read in 1 MiB blocks (a whole-file
// copy was a fifth of a 24 MB ASCII STL's load).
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

// Returns true for a binary STL (its size matches its count), which is then read by
// detail::LoadBinaryStl instead of assimp; *triangles gets the count.
bool PrecheckStl(const std::string& path, const LoadOptions& options, uint32_t* triangles) {
  const uint64_t size = std::filesystem::file_size(path);
  const std::string head = ReadBytes(path, 1024);
  if (size >= 84) {
    uint32_t count;
    std::memcpy(&count, head.data() + 80, 4);  // little-endian, as is every host we build on
    const uint64_t expected = 84 + 50 * uint64_t{count};
    if (expected == size) {
      if (count == 0) Fail(path, "contains no triangles");
      CheckTriangleBudget(path, count, options);
      *triangles = count;
      return true;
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
  return false;
}

// ---------------------------------------------------------------------------------------
// PLY. We parse the header and walk the body far enough to know that every element the
// header announces is really there, without storing anything: that turns a header claim
// assimp would allocate for into an error, and a file cut short (which assimp may accept
// with garbage indices) into "truncated".

struct PlyProperty {
  bool isList = false;
  int countSize = 0;  // list length type, bytes
  bool countSigned = false;
  int valueSize = 0;  // scalar (or list item) type, bytes
  std::string name;
};

struct PlyElement {
  std::string name;
  uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

// Size in bytes of a PLY scalar type name; 0 when unknown.
int PlyTypeSize(std::string_view type, bool* isSigned) {
  *isSigned = true;
  if (type == "char" || type == "int8") return 1;
  if (type == "short" || type == "int16") return 2;
  if (type == "int" || type == "int32") return 4;
  if (type == "float" || type == "float32") return 4;
  if (type == "double" || type == "float64") return 8;
  *isSigned = false;
  if (type == "uchar" || type == "uint8") return 1;
  if (type == "ushort" || type == "uint16") return 2;
  if (type == "uint" || type == "uint32") return 4;
  return 0;
}

uint64_t ReadUnsigned(const unsigned char* p, int size, bool bigEndian) {
  uint64_t v = 0;
  for (int i = 0; i < size; ++i) v |= uint64_t{p[bigEndian ? size - 1 - i : i]} << (8 * i);
  return v;
}

[[noreturn]] void FailPlyShort(const std::string& path, const PlyElement& e, uint64_t have) {
  Fail(path, "truncated PLY: header claims " + Str(e.count) + " '" + e.name +
                 "' elements, the file ends after " + Str(have));
}

void PrecheckPly(const std::string& path, const LoadOptions& options) {
  const std::string data = ReadBytes(path);
  auto malformed = [&](const std::string& what) { Fail(path, "malformed PLY header: " + what); };

  // Header: lines up to "end_header".
  std::vector<PlyElement> elements;
  std::string format;
  size_t pos = 0;
  bool first = true, ended = false;
  while (pos < data.size()) {
    size_t eol = data.find('\n', pos);
    if (eol == std::string::npos) eol = data.size();
    const std::string_view line(data.data() + pos, eol - pos);
    pos = std::min(eol + 1, data.size());
    const auto words = SplitWords(line);
    if (first) {
      if (words.size() != 1 || words[0] != "ply") malformed("the file does not start with 'ply'");
      first = false;
      continue;
    }
    if (words.empty() || words[0] == "comment" || words[0] == "obj_info") continue;
    if (words[0] == "end_header") {
      ended = true;
      break;
    }
    if (words[0] == "format") {
      if (words.size() < 2) malformed("bad format line");
      format = std::string(words[1]);
    } else if (words[0] == "element") {
      PlyElement e;
      if (words.size() != 3 || !ParseUint(words[2], &e.count) || e.count > UINT32_MAX) {
        malformed("bad element line '" + OneLine(line) + "'");
      }
      e.name = std::string(words[1]);
      elements.push_back(std::move(e));
    } else if (words[0] == "property") {
      if (elements.empty()) malformed("property before any element");
      PlyProperty p;
      bool isSigned = false;
      if (words.size() == 5 && words[1] == "list") {
        p.isList = true;
        p.countSize = PlyTypeSize(words[2], &p.countSigned);
        p.valueSize = PlyTypeSize(words[3], &isSigned);
        p.name = std::string(words[4]);
        if (p.countSize == 0 || p.countSize == 8 || p.valueSize == 0) {
          malformed("bad list property '" + OneLine(line) + "'");
        }
      } else if (words.size() == 3) {
        p.valueSize = PlyTypeSize(words[1], &isSigned);
        p.name = std::string(words[2]);
        if (p.valueSize == 0) malformed("unknown property type '" + std::string(words[1]) + "'");
      } else {
        malformed("bad property line '" + OneLine(line) + "'");
      }
      elements.back().properties.push_back(std::move(p));
    } else {
      malformed("unknown header line '" + OneLine(line) + "'");
    }
  }
  if (!ended) malformed("no 'end_header' line (truncated header?)");
  if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian") {
    malformed("unknown format '" + format + "'");
  }
  for (const PlyElement& e : elements) {
    // assimp allocates per element even when it has nothing to read.
    if (e.count > 0 && e.properties.empty()) {
      malformed("element '" + e.name + "' has no properties");
    }
  }

  uint64_t triangles = 0;
  auto countFace = [&](const PlyElement& e, size_t propIndex, uint64_t n) {
    if (e.name == "face" && propIndex == 0 && n >= 3) triangles += n - 2;
  };

  if (format == "ascii") {
    size_t at = pos;
    // Next whitespace-separated token; false at the end of the data.
    auto next = [&](std::string_view* token) {
      while (at < data.size() && std::isspace(static_cast<unsigned char>(data[at]))) ++at;
      if (at >= data.size()) return false;
      const size_t start = at;
      while (at < data.size() && !std::isspace(static_cast<unsigned char>(data[at]))) ++at;
      *token = std::string_view(data.data() + start, at - start);
      return true;
    };
    std::string_view token;
    for (const PlyElement& e : elements) {
      // Each iteration consumes at least one token, so this ends with the data.
      for (uint64_t i = 0; i < e.count; ++i) {
        for (size_t k = 0; k < e.properties.size(); ++k) {
          if (!next(&token)) FailPlyShort(path, e, i);
          auto requireNumber = [&](std::string_view value) {
            if (!BeginsLikeNumber(value)) {
              Fail(path, "malformed PLY: '" + OneLine(value.substr(0, 30)) + "' is not a number in '" +
                             e.name + "' element " + Str(i));
            }
          };
          if (!e.properties[k].isList) {
            requireNumber(token);
            continue;
          }
          uint64_t n;
          if (!ParseUint(token, &n)) {
            Fail(path, "malformed PLY: bad list length '" + OneLine(token) + "' in '" + e.name +
                           "' element " + Str(i));
          }
          countFace(e, k, n);
          for (uint64_t j = 0; j < n; ++j) {
            if (!next(&token)) FailPlyShort(path, e, i);
            requireNumber(token);
          }
        }
      }
    }
  } else {
    const bool bigEndian = format == "binary_big_endian";
    const auto* bytes = reinterpret_cast<const unsigned char*>(data.data());
    uint64_t at = pos;
    const uint64_t size = data.size();
    for (const PlyElement& e : elements) {
      const bool scalarOnly = std::none_of(e.properties.begin(), e.properties.end(),
                                           [](const PlyProperty& p) { return p.isList; });
      if (scalarOnly) {
        uint64_t stride = 0;
        for (const PlyProperty& p : e.properties) stride += p.valueSize;
        if (stride == 0) continue;
        const uint64_t fit = (size - at) / stride;
        if (fit < e.count) FailPlyShort(path, e, fit);
        at += e.count * stride;
        continue;
      }
      for (uint64_t i = 0; i < e.count; ++i) {
        for (size_t k = 0; k < e.properties.size(); ++k) {
          const PlyProperty& p = e.properties[k];
          if (!p.isList) {
            if (size - at < static_cast<uint64_t>(p.valueSize)) FailPlyShort(path, e, i);
            at += p.valueSize;
            continue;
          }
          if (size - at < static_cast<uint64_t>(p.countSize)) FailPlyShort(path, e, i);
          uint64_t n = ReadUnsigned(bytes + at, p.countSize, bigEndian);
          at += p.countSize;
          if (p.countSigned && (n >> (8 * p.countSize - 1)) != 0) {
            Fail(path, "malformed PLY: negative list length in '" + e.name + "' element " + Str(i));
          }
          if ((size - at) / p.valueSize < n) FailPlyShort(path, e, i);
          at += n * p.valueSize;
          countFace(e, k, n);
        }
      }
    }
  }
  CheckTriangleBudget(path, triangles, options);
}

// ---------------------------------------------------------------------------------------
// OBJ is free-form text with no counts, so a cut-off file is only visible in its last
// line; assimp turns a face cut to two vertices into a line (which we would then drop)
// and random bytes into an empty scene. We check that the file is text and that every
// v/vn/f line is complete. The same pass counts triangles for an early budget check, and
// tells whether the file is plain enough for the tinyobjloader reader (io/obj_reader.h):
// it returns false for what only assimp reads as the assimp path would (line
// continuations, comments after data, polygons of more than 4 corners, repeated object or
// group names, coordinates that are not three plain finite decimals such as "nan").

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

bool PrecheckObj(const std::string& path, const LoadOptions& options, std::string* text) {
  *text = ReadBytes(path);
  const std::string& data = *text;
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
      triangles += args - 2;
      if (args > 4) plain = false;
      for (size_t k = 1; k < words.size() && plain; ++k) {
        const std::string_view w = words[k];
        const size_t slash1 = w.find('/');
        const size_t slash2 = slash1 == std::string_view::npos ? slash1 : w.find('/', slash1 + 1);
        if (slash2 != std::string_view::npos && w.find('/', slash2 + 1) != std::string_view::npos) {
          plain = false;
        } else if (slash1 != std::string_view::npos) {
          plain = PlainIndex(w.substr(slash1 + 1, slash2 == std::string_view::npos ? std::string_view::npos : slash2 - slash1 - 1)) &&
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
          Fail(path, where + "relative vertex index -" + Str(index) + " reaches before the " +
                         "first vertex (" + Str(vertices) + " so far)");
        }
        if (!negative && index > maxIndex) maxIndex = index, maxIndexLine = firstLine;
      }
    }
  }
  if (maxIndex > vertices) {
    Fail(path, "line " + Str(maxIndexLine) + ": face uses vertex " + Str(maxIndex) +
                   " but the file has only " + Str(vertices) + " vertices");
  }
  CheckTriangleBudget(path, triangles, options);
  return plain;
}

// ---------------------------------------------------------------------------------------
// glTF. assimp checks accessors against buffers itself, but a cut-off file only gets "no
// suitable reader found" (its glTF readers refuse it in their format sniffing), so the
// container is checked here for a message that says what is wrong.

// External buffers must lie in the model's directory or below it: a file that nobody
// checked must not make a server read /etc/passwd or a device as vertex data. (Data URIs
// are inline; images are never read by fastshade.)
void CheckBufferUris(const std::string& path, const nlohmann::json& doc) {
  if (!doc.is_object() || !doc.contains("buffers") || !doc["buffers"].is_array()) return;
  for (const auto& buffer : doc["buffers"]) {
    if (!buffer.is_object() || !buffer.contains("uri") || !buffer["uri"].is_string()) continue;
    const std::string uri = buffer["uri"].get<std::string>();
    if (uri.rfind("data:", 0) == 0) continue;
    const std::filesystem::path p(uri);
    bool escapes = p.is_absolute() || uri.find(':') != std::string::npos || uri.find('\\') != std::string::npos;
    for (const auto& part : p) escapes = escapes || part == "..";
    if (escapes) {
      Fail(path, "buffer uri '" + OneLine(uri) + "' points outside the model's directory");
    }
  }
}

// assimp's glTF 2 importer dereferences missing or out-of-range accessors (a primitive
// without POSITION crashed it: fuzz_gltf, seed 1 of the CI smoke run), so every accessor
// a primitive names is checked here first.
void CheckPrimitives(const std::string& path, const nlohmann::json& doc) {
  if (!doc.is_object() || !doc.contains("meshes")) return;
  const size_t accessors = doc.contains("accessors") && doc["accessors"].is_array() ? doc["accessors"].size() : 0;
  auto validAccessor = [&](const nlohmann::json& v) {
    return v.is_number_unsigned() && v.get<uint64_t>() < accessors;
  };
  const nlohmann::json& meshes = doc["meshes"];
  if (!meshes.is_array()) Fail(path, "glTF 'meshes' is not an array");
  for (size_t m = 0; m < meshes.size(); ++m) {
    const nlohmann::json& mesh = meshes[m];
    if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) {
      Fail(path, "glTF mesh " + Str(m) + " has no primitives array");
    }
    const nlohmann::json& primitives = mesh["primitives"];
    for (size_t p = 0; p < primitives.size(); ++p) {
      const nlohmann::json& prim = primitives[p];
      const std::string where = "glTF mesh " + Str(m) + " primitive " + Str(p);
      if (!prim.is_object() || !prim.contains("attributes") || !prim["attributes"].is_object()) {
        Fail(path, where + " has no attributes");
      }
      const nlohmann::json& attributes = prim["attributes"];
      if (!attributes.contains("POSITION")) Fail(path, where + " has no POSITION attribute");
      for (const auto& [name, index] : attributes.items()) {
        if (!validAccessor(index)) Fail(path, where + " attribute " + OneLine(name) + " names no valid accessor");
      }
      if (prim.contains("indices") && !validAccessor(prim["indices"])) {
        Fail(path, where + " indices name no valid accessor");
      }
    }
  }
}

void PrecheckGlb(const std::string& path) {
  const uint64_t size = std::filesystem::file_size(path);
  const std::string head = ReadBytes(path, 12);
  if (head.size() < 12 || head.compare(0, 4, "glTF") != 0) {
    Fail(path, "not a GLB file (no 'glTF' magic)");
  }
  uint32_t length;
  std::memcpy(&length, head.data() + 8, 4);
  if (length != size) {
    Fail(path, std::string(length > size ? "truncated" : "malformed") + " GLB: header says " +
                   Str(length) + " bytes, the file has " + Str(size));
  }
  // The JSON chunk comes first; assimp reports its own errors, we only look at the URIs.
  const std::string chunk = ReadBytes(path, 20);
  uint32_t jsonLength = 0;
  if (chunk.size() == 20) std::memcpy(&jsonLength, chunk.data() + 12, 4);
  if (chunk.size() == 20 && chunk.compare(16, 4, "JSON") == 0 && 20 + uint64_t{jsonLength} <= size) {
    const std::string json = ReadBytes(path, 20 + size_t{jsonLength}).substr(20);
    const nlohmann::json doc = nlohmann::json::parse(json, nullptr, /*allow_exceptions=*/false);
    CheckBufferUris(path, doc);
    CheckPrimitives(path, doc);
  }
}

void PrecheckGltf(const std::string& path) {
  const std::string text = ReadBytes(path);
  // accept() validates without building a document; parse() only to explain a failure.
  if (nlohmann::json::accept(text)) {
    const nlohmann::json doc = nlohmann::json::parse(text);
    CheckBufferUris(path, doc);
    CheckPrimitives(path, doc);
    return;
  }
  try {
    [[maybe_unused]] const auto doc = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    std::string why = e.what();
    const size_t bracket = why.find("] ");
    if (why.rfind("[json.exception", 0) == 0 && bracket != std::string::npos) {
      why = why.substr(bracket + 2);
    }
    Fail(path, "malformed glTF JSON: " + OneLine(why));
  }
  Fail(path, "malformed glTF JSON");
}

// ---------------------------------------------------------------------------------------
// Scene checks and merging.

using detail::Finite;
using detail::Format3;

// One mesh reference of a node, with the node's accumulated transform.
struct Instance {
  const aiMesh* mesh;
  aiMatrix4x4 transform;
};

std::vector<Instance> CollectInstances(const aiScene* scene) {
  std::vector<Instance> instances;
  if (scene->mRootNode == nullptr) return instances;
  // Iterative, so a deep hierarchy cannot overflow the stack.
  std::vector<std::pair<const aiNode*, aiMatrix4x4>> stack{
      {scene->mRootNode, scene->mRootNode->mTransformation}};
  while (!stack.empty()) {
    const auto [node, transform] = stack.back();
    stack.pop_back();
    for (unsigned i = 0; i < node->mNumMeshes; ++i) {
      const unsigned index = node->mMeshes[i];
      if (index < scene->mNumMeshes && scene->mMeshes[index] != nullptr) {
        instances.push_back({scene->mMeshes[index], transform});
      }
    }
    // Children pushed in reverse so they come out in file order.
    for (unsigned i = node->mNumChildren; i-- > 0;) {
      const aiNode* child = node->mChildren[i];
      if (child != nullptr) stack.push_back({child, transform * child->mTransformation});
    }
  }
  return instances;
}

// The raw scene, before post-processing: every index in range (assimp's post-processing
// steps would read out of bounds otherwise), every used coordinate finite, and the
// triangle count (counting instances) within budget. Checking before post-processing
// also means the message is about the file's data, not a derived mesh.
void CheckRawScene(const std::string& path, const aiScene* scene, const LoadOptions& options) {
  uint64_t triangles = 0;
  for (const Instance& inst : CollectInstances(scene)) {
    const aiMesh* mesh = inst.mesh;
    uint64_t meshTriangles = 0;
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      // assimp's post-processing aborts the process on a face without indices (a PLY list
      // of length 0; found by fuzzing, tests/data/bad/zero_index_face.ply).
      if (face.mNumIndices == 0) Fail(path, "face " + Str(f) + " has no vertex indices");
      if (face.mNumIndices >= 3) meshTriangles += face.mNumIndices - 2;
      for (unsigned k = 0; k < face.mNumIndices; ++k) {
        if (face.mIndices[k] >= mesh->mNumVertices) {
          Fail(path, "face " + Str(f) + " has vertex index " + Str(face.mIndices[k]) +
                         " out of range (" + Str(mesh->mNumVertices) + " vertices)");
        }
      }
    }
    if (meshTriangles == 0) continue;  // points and lines: skipped, so not checked
    if (mesh->mVertices == nullptr) Fail(path, "mesh without vertex positions");
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      if (!Finite(mesh->mVertices[v])) {
        Fail(path, "vertex with non-finite coordinates " + Format3(mesh->mVertices[v]));
      }
    }
    triangles += meshTriangles;
  }
  if (triangles == 0) Fail(path, "contains no triangles");
  CheckTriangleBudget(path, triangles, options);
}

// File normals are used only when every one of them is finite and non-zero; otherwise
// (e.g. the all-zero facet normals many STL writers emit) the mesh gets computed normals.
bool UsableNormals(const aiMesh* mesh) {
  if (mesh->mNormals == nullptr) return false;
  for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
    const aiVector3D& n = mesh->mNormals[v];
    if (!Finite(n) || !(n.SquareLength() > 1e-24f)) return false;
  }
  return true;
}

void Append(Mesh& to, const Mesh& from) {
  const auto base = static_cast<uint32_t>(to.positions.size());
  to.positions.insert(to.positions.end(), from.positions.begin(), from.positions.end());
  to.normals.insert(to.normals.end(), from.normals.begin(), from.normals.end());
  to.indices.reserve(to.indices.size() + from.indices.size());
  for (uint32_t i : from.indices) to.indices.push_back(base + i);
}

Mesh MergeInstances(const std::string& path, const aiScene* scene, const LoadOptions& options) {
  // Meshes with usable file normals go to `withNormals`; the rest to `computed`, which is
  // smoothed as one surface so a model split into several meshes (per material in OBJ)
  // has no shading seams where the parts meet.
  Mesh withNormals, computed;
  for (const Instance& inst : CollectInstances(scene)) {
    const aiMesh* mesh = inst.mesh;
    // SortByPType left each mesh one primitive type; points and lines are skipped.
    if ((mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) == 0) continue;
    const aiMatrix3x3 linear(inst.transform);
    const float det = linear.Determinant();
    // A singular transform flattens the mesh; its normals cannot be carried over.
    const bool invertible = std::isfinite(det) && det != 0.0f;
    const bool keepNormals = invertible && UsableNormals(mesh);
    aiMatrix3x3 normalMatrix = linear;
    if (keepNormals) normalMatrix.Inverse().Transpose();
    // A mirroring transform turns counter-clockwise into clockwise; swap two corners so
    // the front face stays front (what glTF prescribes for negative determinants).
    const bool flip = det < 0.0f;

    Mesh& target = keepNormals ? withNormals : computed;
    if (target.positions.size() + mesh->mNumVertices > UINT32_MAX) {
      Fail(path, "too many vertices for 32-bit indices");
    }
    const auto base = static_cast<uint32_t>(target.positions.size());
    target.positions.reserve(target.positions.size() + mesh->mNumVertices);
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D p = inst.transform * mesh->mVertices[v];
      target.positions.emplace_back(p.x, p.y, p.z);
      if (keepNormals) {
        aiVector3D n = normalMatrix * mesh->mNormals[v];
        const float len = n.Length();
        n = len > 0.0f ? n / len : aiVector3D(0, 1, 0);
        target.normals.emplace_back(n.x, n.y, n.z);
      }
    }
    target.indices.reserve(target.indices.size() + 3 * size_t{mesh->mNumFaces});
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;
      for (unsigned k = 0; k < 3; ++k) {
        const unsigned index = face.mIndices[flip && k > 0 ? 3 - k : k];
        if (index >= mesh->mNumVertices) {
          Fail(path, "face " + Str(f) + " has vertex index " + Str(index) + " out of range (" +
                         Str(mesh->mNumVertices) + " vertices)");
        }
        target.indices.push_back(base + index);
      }
    }
  }
  // Transformed positions can overflow (a huge scale); catch that before smoothing.
  for (const Vec3& p : computed.positions) {
    if (!Finite(aiVector3D(p.x, p.y, p.z))) {
      Fail(path, "vertex with non-finite coordinates " + Format3(aiVector3D(p.x, p.y, p.z)) +
                     " after its node transform");
    }
  }
  if (!computed.indices.empty()) {
    ComputeSmoothNormals(computed, options.crease_angle_deg);
  }
  if (withNormals.indices.empty()) return computed;
  withNormals = io::JoinIdenticalVertices(
      {withNormals.positions, withNormals.indices, withNormals.normals, withNormals.indices});
  Append(withNormals, computed);
  return withNormals;
}

// direct: binary STL and plain OBJ by our own readers (else everything through assimp).
Mesh Load(const std::string& path, const LoadOptions& options, bool direct) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) Fail(path, "no such file");
  if (std::filesystem::is_directory(status)) Fail(path, "is a directory, not a model file");

  const std::optional<Format> format = FormatOf(path);
  if (!format) {
    const std::string ext = std::filesystem::path(path).extension().string();
    Fail(path,
         (ext.empty() ? std::string("no file extension") : "unknown model format '" + ext + "'") +
             " (expected .obj, .ply, .stl, .gltf or .glb)");
  }
  uint32_t stlTriangles = 0;
  bool binaryStl = false;
  bool plainObj = false;
  std::string objText;
  try {
    switch (*format) {
      case Format::kObj:
        plainObj = PrecheckObj(path, options, &objText);
        break;
      case Format::kPly:
        PrecheckPly(path, options);
        break;
      case Format::kStl:
        binaryStl = PrecheckStl(path, options, &stlTriangles);
        break;
      case Format::kGltf:
        PrecheckGltf(path);
        break;
      case Format::kGlb:
        PrecheckGlb(path);
        break;
    }
  } catch (const std::filesystem::filesystem_error& e) {
    Fail(path, e.code().message());
  } catch (const std::bad_alloc&) {
    Fail(path, "out of memory while reading");
  }

  if (binaryStl && direct) {
    Mesh mesh;
    try {
      mesh = detail::LoadBinaryStl(path, stlTriangles, options);
    } catch (const std::bad_alloc&) {
      Fail(path, "out of memory while loading");
    }
    // No ValidateMesh: the reader's mesh is valid by construction (indices are its own,
    // positions checked finite, normals unit or smooth), and ValidateMesh's pass over a
    // 1M-triangle mesh with facet normals (3M positions and normals) cost ~3.6 ms of the
    // load. The renderer validates every scene it is given anyway; the tests hold the
    // reader to the assimp path's mesh, which is validated.
    return mesh;
  }

  if (plainObj && direct) {
    std::optional<Mesh> mesh;
    try {
      mesh = detail::LoadObjWithTinyobj(path, objText, options);
    } catch (const std::bad_alloc&) {
      Fail(path, "out of memory while loading");
    }
    if (mesh) {
      ValidateMesh(*mesh, path);
      return std::move(*mesh);
    }
  }
  objText = std::string();

  // No DefaultLogger is created: assimp then logs to its NullLogger, so nothing but our
  // error reaches stdout/stderr.
  Assimp::Importer importer;
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = nullptr;
  try {
    // Read without post-processing first, so the raw data can be checked before the
    // steps that trust it run.
    scene = importer.ReadFile(path, 0);
    if (scene == nullptr) {
      const std::string why = ExplainAssimpError(OneLine(importer.GetErrorString()));
      // assimp's wording when every importer's format sniffing refused the file.
      if (why.empty() || why.find("No suitable reader found") != std::string::npos) {
        Fail(path, "malformed file: assimp cannot read it as " +
                       std::filesystem::path(path).extension().string().substr(1));
      }
      Fail(path, why);
    }
    CheckRawScene(path, scene, options);
    // Deliberately no aiProcess_GenNormals/GenSmoothNormals: ComputeSmoothNormals is ours.
    // Nor aiProcess_JoinIdenticalVertices: far too slow on big meshes, and both of our
    // paths weld vertices themselves (JoinIdenticalVertices here, ComputeSmoothNormals).
    scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_SortByPType);
    if (scene == nullptr) Fail(path, OneLine(importer.GetErrorString()));
  } catch (const Error&) {
    throw;
  } catch (const std::bad_alloc&) {
    Fail(path, "out of memory while loading");
  } catch (const std::exception& e) {
    Fail(path, OneLine(e.what()));
  }

  Mesh mesh = MergeInstances(path, scene, options);
  if (mesh.indices.empty()) Fail(path, "contains no triangles");
  ValidateMesh(mesh, path);
  return mesh;
}

}  // namespace

Mesh LoadModel(const std::string& path, const LoadOptions& options) {
  return Load(path, options, /*direct=*/true);
}

namespace detail {

Mesh LoadModelWithAssimp(const std::string& path, const LoadOptions& options) {
  return Load(path, options, /*direct=*/false);
}

}  // namespace detail

}  // namespace fastshade
