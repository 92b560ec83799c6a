#include "io/reader_util.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "fastshade/error.h"
#include "geometry/weld.h"

namespace fastshade::io {

void Fail(const std::string& path, const std::string& problem) { throw Error(path + ": " + problem); }

uint16_t MaterialSlots::Fallback() {
  if (fallback_ < 0) {
    fallback_ = int(materials_.size());
    materials_.push_back(Material{});
  }
  return uint16_t(fallback_);
}

uint16_t MaterialSlots::Slot(std::optional<uint64_t> fileIndex) {
  if (!fileIndex || *fileIndex >= slotOf_.size()) return Fallback();
  int& slot = slotOf_[*fileIndex];
  if (slot == kUnresolved) {
    const std::optional<Material> m = read_(*fileIndex);
    if (!m || materials_.size() >= kMaxMeshMaterials - 1) {
      slot = Fallback();
    } else {
      slot = int(materials_.size());
      materials_.push_back(*m);
      fromFile_ = true;
    }
  }
  return uint16_t(slot);
}

void MaterialSlots::Finish(Mesh& mesh) {
  if (fromFile_) {
    mesh.materials = std::move(materials_);
  } else {
    mesh.materials.clear();
    mesh.triangle_materials.clear();
  }
}

void Warn(const std::string& path, const std::string& problem, const LoadOptions& options) {
  const std::string message = path + ": " + OneLine(problem);
  if (options.warning) {
    options.warning(message);
  } else {
    std::fprintf(stderr, "fastshade: warning: %s\n", message.c_str());
  }
}

std::string OneLine(std::string_view text) {
  std::string out;
  bool space = false;
  for (char ch : text) {
    const bool isSpace = ch == ' ' || ch == '\t' || ch == '\n' || ch == '\r' || ch == '\f' || ch == '\v';
    if (isSpace) {
      space = !out.empty();
      continue;
    }
    if (static_cast<unsigned char>(ch) < 0x20) continue;
    if (space) out += ' ';
    space = false;
    out += ch;
  }
  constexpr size_t kMaxLength = 300;
  if (out.size() > kMaxLength) out = out.substr(0, kMaxLength) + "...";
  return out;
}

std::string ReadBytes(const std::string& path, size_t maxBytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, std::string("cannot open (") + std::strerror(errno) + ")");
  std::string data;
  in.seekg(0, std::ios::end);
  const auto size = static_cast<size_t>(in.tellg());
  in.seekg(0);
  data.resize(std::min(size, maxBytes));
  in.read(data.data(), static_cast<std::streamsize>(data.size()));
  if (static_cast<size_t>(in.gcount()) != data.size()) Fail(path, "read error");
  return data;
}

std::string Str(uint64_t v) { return std::to_string(v); }

void CheckTriangleBudget(const std::string& path, uint64_t triangles, const LoadOptions& options) {
  if (triangles > options.max_triangles) {
    Fail(path, "model has " + Str(triangles) + " triangles, more than the limit of " + Str(options.max_triangles));
  }
}

std::vector<std::string_view> SplitWords(std::string_view line) {
  std::vector<std::string_view> words;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

bool ParseUint(std::string_view s, uint64_t* out) {
  if (s.empty() || s.size() > 19) return false;
  uint64_t v = 0;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
    v = v * 10 + static_cast<uint64_t>(c - '0');
  }
  *out = v;
  return true;
}

Mesh JoinIdenticalVertices(const IndexedCorners& corners) {
  using detail::FoldedBits;
  const Vec3* positions = corners.positions.data();
  const Vec3* normals = corners.normals.data();
  const uint32_t* positionOf = corners.positionOf.data();
  const uint32_t* normalOf = corners.normalOf.data();
  Mesh mesh;
  mesh.indices.resize(corners.positionOf.size());
  const std::vector<uint32_t> first = detail::WeldCorners<6>(
      corners.positionOf.size(),
      [&](size_t c) {
        const Vec3 p = positions[positionOf[c]], q = normals[normalOf[c]];
        return detail::WeldKey<6>{FoldedBits(p.x), FoldedBits(p.y), FoldedBits(p.z),
                                  FoldedBits(q.x), FoldedBits(q.y), FoldedBits(q.z)};
      },
      mesh.indices.data());
  mesh.positions.resize(first.size());
  mesh.normals.resize(first.size());
  for (size_t v = 0; v < first.size(); ++v) {
    mesh.positions[v] = positions[positionOf[first[v]]];
    mesh.normals[v] = normals[normalOf[first[v]]];
  }
  return mesh;
}

// Text behind a byte order mark, as exporters on Windows write it: UTF-16 (either byte
// order) as UTF-8, and UTF-8 without its mark. Some of assimp's text importers decode
// UTF-16 themselves, others (Collada's XML parser) refuse it as malformed; all of them read
// UTF-8. nullopt for a file without a mark, which is read as it is; throws Error for
// UTF-16 that is cut short or has an unpaired surrogate.
std::optional<std::string> DecodeMarkedText(const std::string& path) {
  const std::string head = ReadBytes(path, 3);
  const bool utf8 = head.size() == 3 && head == "\xEF\xBB\xBF";
  const bool le = head.size() >= 2 && head[0] == '\xFF' && head[1] == '\xFE';
  const bool be = head.size() >= 2 && head[0] == '\xFE' && head[1] == '\xFF';
  if (!utf8 && !le && !be) return std::nullopt;
  const std::string bytes = ReadBytes(path);
  if (utf8) return bytes.substr(3);
  if (bytes.size() % 2 != 0) Fail(path, "UTF-16 text with an odd number of bytes (cut short?)");
  std::string out;
  out.reserve(bytes.size() / 2);
  auto unit = [&](size_t i) {
    const auto a = static_cast<unsigned char>(bytes[i]), b = static_cast<unsigned char>(bytes[i + 1]);
    return le ? uint32_t(a) | uint32_t(b) << 8 : uint32_t(a) << 8 | uint32_t(b);
  };
  for (size_t i = 2; i < bytes.size(); i += 2) {
    uint32_t c = unit(i);
    if (c >= 0xDC00 && c < 0xE000) Fail(path, "malformed UTF-16 text (unpaired surrogate)");
    if (c >= 0xD800 && c < 0xDC00) {
      const uint32_t low = i + 2 < bytes.size() ? unit(i + 2) : 0;
      if (low < 0xDC00 || low >= 0xE000) Fail(path, "malformed UTF-16 text (unpaired surrogate)");
      c = 0x10000 + ((c - 0xD800) << 10) + (low - 0xDC00);
      i += 2;
    }
    if (c < 0x80) {
      out += char(c);
    } else if (c < 0x800) {
      out += char(0xC0 | c >> 6), out += char(0x80 | (c & 0x3F));
    } else if (c < 0x10000) {
      out += char(0xE0 | c >> 12), out += char(0x80 | (c >> 6 & 0x3F)), out += char(0x80 | (c & 0x3F));
    } else {
      out += char(0xF0 | c >> 18), out += char(0x80 | (c >> 12 & 0x3F));
      out += char(0x80 | (c >> 6 & 0x3F)), out += char(0x80 | (c & 0x3F));
    }
  }
  return out;
}

}  // namespace fastshade::io
