// The importers module's entry (io/importers.h): the table of what assimp and draco do
// for the library, and the two facts about the installed assimp.
#include <assimp/version.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <string>
#include <vector>

#include "io/importers.h"
#include "io/reader_util.h"

namespace fastshade::io::importers {

// "*.3ds;*.obj;..." as [".3ds", ".obj", ...], lower case, sorted, without repeats.
std::vector<std::string> AssimpExtensions() {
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

std::string AssimpVersion() {
  return Str(aiGetVersionMajor()) + "." + Str(aiGetVersionMinor()) + "." + Str(aiGetVersionPatch());
}

}  // namespace fastshade::io::importers

extern "C" __attribute__((visibility("default"))) const fastshade::io::ImporterTable* fastshade_importers() {
  namespace m = fastshade::io::importers;
  static constexpr fastshade::io::ImporterTable kTable{fastshade::io::kImportersVersion,
                                                       m::ReadWithAssimp,
                                                       m::AssimpExtensions,
                                                       m::AssimpVersion,
                                                       m::AssimpMayOpen,
                                                       m::DecodeDracoMesh};
  return &kTable;
}
