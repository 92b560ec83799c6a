// The third-party importers, assimp (every format it reads) and draco (compressed glTF),
// live in a module of their own, libfastshade_importers.so beside libfastshade.so, which
// the library loads when the first file needs one of them. A process that never meets
// such a file never pays their relocations and static initializers at its start, which
// weigh as much as a small thumbnail's whole render (docs/PERFORMANCE.md, "Thumbnails and
// batches").
//
// The module is built from this tree with the same compiler, so the table passes C++
// types (std::string, Mesh) and exceptions (Error) across: it is an internal interface,
// not a plugin ABI, and the version only catches a module left over from another build.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "fastshade/io.h"
#include "fastshade/mesh.h"
#include "io/gltf_draco.h"

namespace fastshade::io {

inline constexpr int kImportersVersion = 1;

struct ImporterTable {
  int version;
  Mesh (*readWithAssimp)(const std::string& path, const LoadOptions& options);
  std::vector<std::string> (*assimpExtensions)();
  std::string (*assimpVersion)();
  bool (*assimpMayOpen)(const std::string& model, const std::string& file);
  std::string (*decodeDracoMesh)(std::span<const uint8_t> bytes, std::span<const DracoAttributeRequest> requests,
                                 DracoMesh* mesh);
};

// The module's table, loaded once (thread-safe); throws Error naming the module's path and
// the loader's reason where it cannot be loaded.
const ImporterTable& Importers();

// The module's side: the implementations behind the table (io/assimp_reader.cc,
// io/importers_module.cc, io/gltf_draco.cc), compiled into the module only.
namespace importers {
Mesh ReadWithAssimp(const std::string& path, const LoadOptions& options);
std::vector<std::string> AssimpExtensions();
std::string AssimpVersion();
bool AssimpMayOpen(const std::string& model, const std::string& file);
std::string DecodeDracoMesh(std::span<const uint8_t> bytes, std::span<const DracoAttributeRequest> requests,
                            DracoMesh* mesh);
}  // namespace importers

}  // namespace fastshade::io

// The module's one exported symbol.
extern "C" const fastshade::io::ImporterTable* fastshade_importers();
