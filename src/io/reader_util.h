// What the model readers (io/*_reader.cc) share: their one-line errors, reading the head
// of a file, the triangle budget, the token tests of the text formats and the weld by
// position and normal. One copy of each, so that every format words a problem alike.
#pragma once

#include <cctype>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "fastshade/io.h"
#include "fastshade/mesh.h"

namespace fastshade::io {

// Throws Error "PATH: problem", the form of every loader message.
[[noreturn]] void Fail(const std::string& path, const std::string& problem);

// Hands "PATH: problem" to options.warning, or writes it to stderr where there is none.
void Warn(const std::string& path, const std::string& problem, const LoadOptions& options);

// `text` as one line of at most 300 characters: runs of white space become one space,
// other control characters are dropped. assimp's messages and quoted file content can
// span lines and carry trailing white space; ours are one line.
std::string OneLine(std::string_view text);

// Up to maxBytes from the start of the file (all of it by default); throws Error
// "PATH: cannot open (<reason>)" or "PATH: read error".
std::string ReadBytes(const std::string& path, size_t maxBytes = SIZE_MAX);

// Text behind a byte order mark, as exporters on Windows write it: UTF-16 (either byte
// order) decoded to UTF-8, UTF-8 without its mark; nullopt for a file without a mark.
// Throws Error for UTF-16 that is cut short or has an unpaired surrogate.
std::optional<std::string> DecodeMarkedText(const std::string& path);

// A file's materials as a mesh's materials list (Mesh::materials): each material index of
// the file that triangles use gets a slot the first time it is asked for, its Material from
// `read` (nullopt: none usable, the model's material applies); the model's default
// material takes the slot of every triangle without a material of its own. The mesh gets
// no materials where no triangle had a usable one.
class MaterialSlots {
 public:
  using Reader = std::function<std::optional<Material>(uint64_t fileIndex)>;
  MaterialSlots(uint64_t fileMaterials, Reader read) : read_(std::move(read)), slotOf_(fileMaterials, kUnresolved) {}

  // The slot of file material `fileIndex` (nullopt or out of range: the default's).
  uint16_t Slot(std::optional<uint64_t> fileIndex);
  // Sets mesh.materials, and clears mesh.triangle_materials where no slot is the file's.
  void Finish(Mesh& mesh);

 private:
  static constexpr int kUnresolved = -1;
  uint16_t Fallback();
  Reader read_;
  std::vector<int> slotOf_;
  std::vector<Material> materials_;
  int fallback_ = -1;
  bool fromFile_ = false;
};

// A count in decimal, for messages.
std::string Str(uint64_t v);

// Throws Error when `triangles` is over options.max_triangles.
void CheckTriangleBudget(const std::string& path, uint64_t triangles, const LoadOptions& options);

// Whether an ASCII token begins as assimp's number parsers require (fast_atoreal_move
// throws otherwise, and assimp's STL and PLY readers then leak what they were building):
// an optional sign, then a digit, a point and a digit, or nan or inf. Inline: the ASCII
// STL and PLY prechecks call it for every number of the file.
inline bool BeginsLikeNumber(std::string_view token) {
  size_t q = !token.empty() && (token[0] == '-' || token[0] == '+');
  auto isDigit = [](char c) { return c >= '0' && c <= '9'; };
  auto named = [&](std::string_view w) {
    if (token.size() < q + w.size()) return false;
    for (size_t i = 0; i < w.size(); ++i) {
      if (std::tolower(static_cast<unsigned char>(token[q + i])) != w[i]) return false;
    }
    return true;
  };
  return (q < token.size() && isDigit(token[q])) ||
         (q + 1 < token.size() && token[q] == '.' && isDigit(token[q + 1])) || named("nan") || named("inf");
}

// The words of a line, separated by spaces, tabs and carriage returns.
std::vector<std::string_view> SplitWords(std::string_view line);

// A decimal of 1 to 19 digits and nothing else; false (and *out untouched) otherwise.
bool ParseUint(std::string_view s, uint64_t* out);

// Triangle corners that index a position array and a normal array each (the same index
// array for both when the mesh has one normal per position).
struct IndexedCorners {
  std::span<const Vec3> positions;
  std::span<const uint32_t> positionOf;  // one per corner
  std::span<const Vec3> normals;
  std::span<const uint32_t> normalOf;  // one per corner
};

// One vertex per distinct (position, normal), compared by bits with -0 counted as +0,
// numbered in order of first use. This replaces assimp's aiProcess_JoinIdenticalVertices,
// which compares every attribute through a spatial sort and is far slower on big meshes;
// the weld (detail::WeldCorners, parallel, deterministic) does the same job for our two
// attributes. Shared by the assimp path and the OBJ reader, so both weld alike.
Mesh JoinIdenticalVertices(const IndexedCorners& corners);

}  // namespace fastshade::io
