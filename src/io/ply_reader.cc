// PLY. The precheck parses the header and walks the body far enough to know that every
// element the header announces is really there, without storing anything: that turns a
// header claim assimp would allocate for into an error, and a file cut short (which
// assimp may accept with garbage indices) into "truncated". assimp then reads the file.

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "fastshade/io.h"
#include "io/model_reader.h"
#include "io/reader_util.h"

namespace fastshade::io {

namespace {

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

// The white space of assimp's PLY lines (a line break ends the line before).
bool IsPlySpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

uint64_t ReadUnsigned(const unsigned char* p, int size, bool bigEndian) {
  uint64_t v = 0;
  for (int i = 0; i < size; ++i) v |= uint64_t{p[bigEndian ? size - 1 - i : i]} << (8 * i);
  return v;
}

[[noreturn]] void FailPlyShort(const std::string& path, const PlyElement& e, uint64_t have) {
  Fail(path,
       "truncated PLY: header claims " + Str(e.count) + " '" + e.name + "' elements, the file ends after " + Str(have));
}

// The list that assimp takes as a face's (or strip's) corners: the property named
// vertex_indices or vertex_index (a list) of an element named face or tristrips; -1 when
// the element has none.
int CornerList(const PlyElement& e) {
  if (e.name != "face" && e.name != "tristrips") return -1;
  for (size_t k = 0; k < e.properties.size(); ++k) {
    const PlyProperty& p = e.properties[k];
    if (p.isList && (p.name == "vertex_indices" || p.name == "vertex_index")) return int(k);
  }
  return -1;
}

Prechecked PrecheckPly(const std::string& path, const LoadOptions& options) {
  const std::string data = ReadBytes(path);
  auto malformed = [&](const std::string& what) { Fail(path, "malformed PLY header: " + what); };

  // Header: lines up to "end_header", read as assimp reads them. assimp skips a line it
  // does not know (old Blender exporters write "Created by Blender3D ..." without
  // `comment`), and such a line ends the property list of the element before it: the
  // property lines after it, up to the next `element`, belong to no element. A comment
  // inside a property list is skipped.
  std::vector<PlyElement> elements;
  std::string format;
  size_t pos = 0;
  uint64_t lineNumber = 0;
  bool first = true, ended = false, inElement = false;
  while (pos < data.size()) {
    size_t eol = data.find('\n', pos);
    if (eol == std::string::npos) eol = data.size();
    const std::string_view line(data.data() + pos, eol - pos);
    pos = std::min(eol + 1, data.size());
    ++lineNumber;
    const auto words = SplitWords(line);
    if (first) {
      if (words.size() != 1 || words[0] != "ply") malformed("the file does not start with 'ply'");
      first = false;
      continue;
    }
    if (words.empty() || words[0] == "comment") continue;
    if (words[0] == "end_header") {
      ended = true;
      break;
    }
    if (words[0] == "element") {
      PlyElement e;
      if (words.size() != 3 || !ParseUint(words[2], &e.count) || e.count > UINT32_MAX) {
        malformed("bad element line '" + OneLine(line) + "'");
      }
      e.name = std::string(words[1]);
      elements.push_back(std::move(e));
      inElement = true;
    } else if (words[0] == "property") {
      if (!inElement) continue;  // assimp ignores it too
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
        if (p.valueSize == 0) malformed("unknown property type '" + OneLine(words[1]) + "'");
      } else {
        malformed("bad property line '" + OneLine(line) + "'");
      }
      elements.back().properties.push_back(std::move(p));
    } else {
      if (words[0] == "format" && words.size() >= 2) format = std::string(words[1]);
      inElement = false;
    }
  }
  if (!ended) malformed("no 'end_header' line (truncated header?)");
  if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian") {
    malformed("unknown format '" + OneLine(format) + "'");
  }
  for (const PlyElement& e : elements) {
    // assimp allocates per element even when it has nothing to read.
    if (e.count > 0 && e.properties.empty()) {
      malformed("element '" + e.name + "' has no properties");
    }
  }

  // Every face's corner count against the per-face limit, and the triangles they make
  // (n - 2 for a polygon or a strip of n corners) against the triangle budget, before
  // assimp stores or triangulates anything: assimp's triangulation of one polygon takes
  // time quadratic in its corners.
  uint64_t triangles = 0;
  // `line`: the line of an ASCII element, 0 in a binary file.
  auto countCorners = [&](const PlyElement& e, uint64_t i, uint64_t n, uint64_t line) {
    if (e.name == "face" && n > options.max_face_vertices) {
      Fail(path, "PLY " + (line ? "line " + Str(line) + ": " : std::string()) + "'face' element " + Str(i) + " has " +
                     Str(n) + " corners, more than the limit of " + Str(options.max_face_vertices) +
                     " per face (--max-face-vertices)");
    }
    if (n >= 3) triangles += n - 2;
  };

  if (format == "ascii") {
    // assimp reads one element per line: the values a line lacks are zeros to it (a list
    // whose length outruns its line gets zero indices), and the rest of a line is
    // ignored. So every element must have its values on its own line. Blank lines are
    // skipped (assimp skips the line break after a line, which covers CR LF).
    size_t at = pos;
    auto nextLine = [&](std::string_view* line) {
      while (at < data.size()) {
        size_t eol = data.find('\n', at);
        if (eol == std::string::npos) eol = data.size();
        *line = std::string_view(data.data() + at, eol - at);
        at = eol + 1;
        ++lineNumber;
        if (std::any_of(line->begin(), line->end(), [](char c) { return !IsPlySpace(c); })) return true;
      }
      return false;
    };
    std::string_view line;
    for (const PlyElement& e : elements) {
      const int cornerList = CornerList(e);
      for (uint64_t i = 0; i < e.count; ++i) {
        if (!nextLine(&line)) FailPlyShort(path, e, i);
        // The words of the line, one at a time (no allocation per line: this runs for
        // every element of the file).
        size_t p = 0, used = 0;
        std::string_view token;
        auto nextWord = [&] {
          while (p < line.size() && IsPlySpace(line[p])) ++p;
          if (p == line.size()) return false;
          const size_t start = p;
          while (p < line.size() && !IsPlySpace(line[p])) ++p;
          token = line.substr(start, p - start);
          ++used;
          return true;
        };
        auto where = [&] { return "line " + Str(lineNumber); };
        auto tooFew = [&] {
          // A last line without its line break is a file cut short.
          if (at > data.size()) FailPlyShort(path, e, i);
          Fail(path, "malformed PLY: " + where() + ": '" + e.name + "' element " + Str(i) + " ends after " + Str(used) +
                         " values, too few for its properties (one element per line)");
        };
        auto requireNumber = [&] {
          if (!BeginsLikeNumber(token)) {
            Fail(path, "malformed PLY: '" + OneLine(token.substr(0, 30)) + "' is not a number in '" + e.name +
                           "' element " + Str(i) + " (" + where() + ")");
          }
        };
        for (size_t k = 0; k < e.properties.size(); ++k) {
          if (!nextWord()) tooFew();
          if (!e.properties[k].isList) {
            requireNumber();
            continue;
          }
          uint64_t n;
          if (!ParseUint(token, &n)) {
            Fail(path, "malformed PLY: " + where() + ": bad list length '" + OneLine(token.substr(0, 30)) + "' in '" +
                           e.name + "' element " + Str(i));
          }
          if (int(k) == cornerList) countCorners(e, i, n, lineNumber);
          for (uint64_t j = 0; j < n; ++j) {
            if (!nextWord()) tooFew();
            requireNumber();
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
      const bool scalarOnly =
          std::none_of(e.properties.begin(), e.properties.end(), [](const PlyProperty& p) { return p.isList; });
      if (scalarOnly) {
        uint64_t stride = 0;
        for (const PlyProperty& p : e.properties) stride += p.valueSize;
        if (stride == 0) continue;
        const uint64_t fit = (size - at) / stride;
        if (fit < e.count) FailPlyShort(path, e, fit);
        at += e.count * stride;
        continue;
      }
      const int cornerList = CornerList(e);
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
          if (int(k) == cornerList) countCorners(e, i, n, 0);
          if ((size - at) / p.valueSize < n) FailPlyShort(path, e, i);
          at += n * p.valueSize;
        }
      }
    }
  }
  CheckTriangleBudget(path, triangles, options);
  return {};
}

constexpr std::string_view kPlyExtensions[] = {".ply"};

}  // namespace

constinit const ModelReader kPlyReader = {kPlyExtensions, PrecheckPly};

}  // namespace fastshade::io
