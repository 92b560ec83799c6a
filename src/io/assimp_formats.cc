// Every other format assimp reads: the reader entry, which the loader consults after the
// direct readers' table for the extensions the installed assimp takes (AssimpExtensions,
// io/importers.cc), so that LoadModel takes whatever it takes. These files have no
// precheck of their own: assimp's importer reads them, and ReadWithAssimp checks the raw
// scene it makes (indices, finite numbers, the triangle budget) before any
// post-processing trusts it (docs/ROBUSTNESS.md says what that leaves to assimp).

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fastshade/io.h"
#include "io/model_reader.h"
#include "io/reader_util.h"

namespace fastshade::io {

namespace {

// The whitespace-separated tokens of a text head, '#' comments skipped.
std::vector<std::string> HeadTokens(const std::string& head, size_t count) {
  std::vector<std::string> tokens;
  size_t i = 0;
  while (i < head.size() && tokens.size() < count) {
    const unsigned char c = static_cast<unsigned char>(head[i]);
    if (c == '#') {
      while (i < head.size() && head[i] != '\n') ++i;
    } else if (std::isspace(c)) {
      ++i;
    } else {
      const size_t start = i;
      while (i < head.size() && !std::isspace(static_cast<unsigned char>(head[i])) && head[i] != '#') ++i;
      tokens.push_back(head.substr(start, i - start));
    }
  }
  return tokens;
}

// A decimal count, or nullopt for anything else (then assimp words the problem).
std::optional<uint64_t> Count(const std::string& token) {
  if (token.empty() || token.size() > 19) return std::nullopt;
  uint64_t v = 0;
  for (const char c : token) {
    if (c < '0' || c > '9') return std::nullopt;
    v = v * 10 + uint64_t(c - '0');
  }
  return v;
}

// assimp's OFF importer reserves memory for the vertex and face counts of the header
// before it reads a line, so a header claiming 353 billion vertices
// (assimp-testmodels' invalid/OutOfMemory.off) takes every page it can get. Each vertex
// line holds at least three numbers ("0 0 0\n", 6 bytes) and each face line a count and
// an index ("1 0\n", 4 bytes): a header claiming more than the file can hold is refused.
void PrecheckOff(const std::string& path, uint64_t size) {
  const std::vector<std::string> tokens = HeadTokens(ReadBytes(path, 4096), 4);
  if (tokens.empty() || tokens[0].size() < 3 ||
      tokens[0].compare(tokens[0].size() - 3, 3, "OFF") != 0) {
    return;  // not the text OFF assimp reads: its own message
  }
  // "nOFF" puts the dimension before the counts.
  const size_t first = tokens[0].find('n') != std::string::npos ? 2 : 1;
  if (tokens.size() < first + 2) return;
  const std::optional<uint64_t> vertices = Count(tokens[first]), faces = Count(tokens[first + 1]);
  if (!vertices || !faces) return;
  // The divisions first, so that the products cannot overflow.
  if (*vertices > size / 6 || *faces > size / 4 || *vertices * 6 + *faces * 4 > size) {
    Fail(path, "truncated OFF: header claims " + Str(*vertices) + " vertices and " +
                   Str(*faces) + " faces, more than the file's " + Str(size) + " bytes can hold");
  }
}

// An empty file gets that said instead of assimp's "no suitable reader"; formats whose
// importer trusts a count in its header have it checked against the file size.
Prechecked PrecheckAssimp(const std::string& path, const LoadOptions&) {
  const uint64_t size = std::filesystem::file_size(path);
  if (size == 0) Fail(path, "empty file");
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".off") PrecheckOff(path, size);
  return {};
}

}  // namespace

// Its extensions are assimp's, known only at run time (AssimpExtensions), so the span
// is empty and the loader asks AssimpExtensions once no direct reader took the file.
constinit const ModelReader kAssimpReader = {{}, PrecheckAssimp};

}  // namespace fastshade::io
