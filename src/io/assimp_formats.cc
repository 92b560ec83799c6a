// Every other format assimp reads: the extensions come from the installed assimp
// (Importer::GetExtensionList), so that LoadModel takes whatever it takes, and the reader
// entry, which the loader consults after the direct readers' table. These files have no
// precheck of their own: assimp's importer reads them, and ReadWithAssimp checks the raw
// scene it makes (indices, finite numbers, the triangle budget) before any
// post-processing trusts it (docs/ROBUSTNESS.md says what that leaves to assimp).

#include <assimp/version.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "fastshade/io.h"
#include "io/model_reader.h"
#include "io/reader_util.h"

namespace fastshade::io {

namespace {

// "*.3ds;*.obj;..." as [".3ds", ".obj", ...], lower case, sorted, without repeats.
std::vector<std::string> ReadExtensionList() {
  const Assimp::Importer importer;
  std::string list;
  importer.GetExtensionList(list);
  std::vector<std::string> out;
  size_t start = 0;
  while (start <= list.size()) {
    size_t end = list.find(';', start);
    if (end == std::string::npos) end = list.size();
    std::string ext = list.substr(start, end - start);
    start = end + 1;
    while (!ext.empty() && (ext.front() == '*' || ext.front() == ' ')) ext.erase(0, 1);
    if (ext.empty()) continue;
    if (ext.front() != '.') ext.insert(0, 1, '.');
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    out.push_back(std::move(ext));
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// A file assimp would read as an empty scene or as "no suitable reader" gets a message
// that says what is wrong with it instead.
Prechecked PrecheckAssimp(const std::string& path, const LoadOptions&) {
  if (std::filesystem::file_size(path) == 0) Fail(path, "empty file");
  return {};
}

}  // namespace

const std::vector<std::string>& AssimpExtensions() {
  // Built once: the importer registers every format, which is not free, and the list
  // cannot change while the process runs.
  static const std::vector<std::string> extensions = ReadExtensionList();
  return extensions;
}

std::string AssimpVersion() {
  return Str(aiGetVersionMajor()) + "." + Str(aiGetVersionMinor()) + "." +
         Str(aiGetVersionPatch());
}

// Its extensions are assimp's, known only at run time (AssimpExtensions), so the span
// is empty and the loader asks AssimpExtensions once no direct reader took the file.
constinit const ModelReader kAssimpReader = {{}, PrecheckAssimp};

}  // namespace fastshade::io
