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

uint64_t ReadUnsigned(const unsigned char* p, int size, bool bigEndian) {
  uint64_t v = 0;
  for (int i = 0; i < size; ++i) v |= uint64_t{p[bigEndian ? size - 1 - i : i]} << (8 * i);
  return v;
}

[[noreturn]] void FailPlyShort(const std::string& path, const PlyElement& e, uint64_t have) {
  Fail(path, "truncated PLY: header claims " + Str(e.count) + " '" + e.name +
                 "' elements, the file ends after " + Str(have));
}

Prechecked PrecheckPly(const std::string& path, const LoadOptions& options) {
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
              Fail(path, "malformed PLY: '" + OneLine(value.substr(0, 30)) +
                             "' is not a number in '" + e.name + "' element " + Str(i));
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
  return {};
}

constexpr std::string_view kPlyExtensions[] = {".ply"};

}  // namespace

constinit const ModelReader kPlyReader = {kPlyExtensions, PrecheckPly};

}  // namespace fastshade::io
