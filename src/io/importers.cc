// Loads the importers module (io/importers.h) on first use, and the library's side of
// everything in it: each function forwards to the module's table.
#include "io/importers.h"

#include <dlfcn.h>

#include <filesystem>
#include <mutex>

#include "fastshade/error.h"
#include "io/model_reader.h"

namespace fastshade::io {

namespace {

// Beside the library: the directory of the shared object this function is in.
std::string ModulePath() {
  Dl_info info{};
  std::filesystem::path dir;
  if (::dladdr(reinterpret_cast<void*>(&ModulePath), &info) != 0 && info.dli_fname != nullptr)
    dir = std::filesystem::path(info.dli_fname).parent_path();
  return (dir / "libfastshade_importers.so").string();
}

const ImporterTable* Load() {
  const std::string path = ModulePath();
  // RTLD_LOCAL: assimp's and draco's symbols stay the module's.
  void* module = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (module == nullptr) {
    const char* why = ::dlerror();
    throw Error("cannot load the model importers (assimp, draco): " + std::string(why ? why : path));
  }
  using Entry = const ImporterTable* (*)();
  const auto entry = reinterpret_cast<Entry>(::dlsym(module, "fastshade_importers"));
  const ImporterTable* table = entry ? entry() : nullptr;
  if (table == nullptr || table->version != kImportersVersion)
    throw Error(path + ": not the importers module of this build of fastshade (reinstall it)");
  return table;  // never unloaded: its code may be on a stack until the process ends
}

}  // namespace

const ImporterTable& Importers() {
  // A failed load is remembered: every later file gets the same error, without another
  // dlopen.
  static std::once_flag once;
  static const ImporterTable* table = nullptr;
  static std::string error;
  std::call_once(once, [] {
    try {
      table = Load();
    } catch (const Error& e) {
      error = e.what();
    }
  });
  if (table == nullptr) throw Error(error);
  return *table;
}

Mesh ReadWithAssimp(const std::string& path, const LoadOptions& options) {
  return Importers().readWithAssimp(path, options);
}

const std::vector<std::string>& AssimpExtensions() {
  // Built once: the importer registers every format, which is not free, and the list
  // cannot change while the process runs.
  static const std::vector<std::string> extensions = Importers().assimpExtensions();
  return extensions;
}

std::string AssimpVersion() { return Importers().assimpVersion(); }

std::string DecodeDracoMesh(std::span<const uint8_t> bytes, std::span<const DracoAttributeRequest> requests,
                            DracoMesh* mesh) {
  return Importers().decodeDracoMesh(bytes, requests, mesh);
}

}  // namespace fastshade::io

namespace fastshade::detail {

bool AssimpMayOpen(const std::string& model, const std::string& file) {
  return io::Importers().assimpMayOpen(model, file);
}

}  // namespace fastshade::detail
