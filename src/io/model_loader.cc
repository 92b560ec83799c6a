// LoadModel: picks the reader for the file's extension (io/model_reader.h) and does what
// every format shares. assimp trusts counts in file headers (a PLY claiming 10^9 vertices
// makes it allocate for all of them), accepts some truncated or garbage files as
// valid-but-smaller models, and reports some problems only as structural validation
// failures. So before assimp sees a file its reader checks the cheap, format-level facts
// (size against header counts, text-ness, complete last lines), and after it the assimp
// reader checks the scene (indices, finite numbers, triangle budget). A reader that can
// read a file itself (binary STL, plain OBJ) does so instead of assimp.

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <new>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "fastshade/io.h"
#include "fastshade/mesh.h"
#include "io/model_reader.h"
#include "io/reader_util.h"

namespace fastshade {

namespace {

using io::Fail;

// Which readers may read a file: the direct readers where they can, else assimp; or
// assimp for every file (after the same prechecks), for the tests that compare the two.
enum class ReaderChoice { kDirectWhereTheyCan, kAssimpOnly };

constexpr const io::ModelReader* kReaders[] = {&io::kObjReader, &io::kPlyReader, &io::kStlReader,
                                               &io::kGltfReader, &io::kGlbReader};

const io::ModelReader* ReaderFor(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (const io::ModelReader* reader : kReaders) {
    for (const std::string_view known : reader->extensions) {
      if (ext == known) return reader;
    }
  }
  return nullptr;
}

// "(expected .obj, .ply, .stl, .gltf or .glb)", from the readers' extensions.
std::string ExpectedExtensions() {
  std::vector<std::string_view> all;
  for (const io::ModelReader* reader : kReaders) {
    all.insert(all.end(), reader->extensions.begin(), reader->extensions.end());
  }
  std::string out = " (expected ";
  for (size_t i = 0; i < all.size(); ++i) {
    if (i > 0) out += i + 1 == all.size() ? " or " : ", ";
    out += all[i];
  }
  return out + ")";
}

Mesh Load(const std::string& path, const LoadOptions& options, ReaderChoice choice) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) Fail(path, "no such file");
  if (std::filesystem::is_directory(status)) Fail(path, "is a directory, not a model file");

  const io::ModelReader* reader = ReaderFor(path);
  if (reader == nullptr) {
    const std::string ext = std::filesystem::path(path).extension().string();
    Fail(path,
         (ext.empty() ? std::string("no file extension") : "unknown model format '" + ext + "'") +
             ExpectedExtensions());
  }
  io::Prechecked prechecked;
  try {
    prechecked = reader->precheck(path, options);
  } catch (const std::filesystem::filesystem_error& e) {
    Fail(path, e.code().message());
  } catch (const std::bad_alloc&) {
    Fail(path, "out of memory while reading");
  }

  if (choice == ReaderChoice::kDirectWhereTheyCan && prechecked.readDirectly) {
    std::optional<Mesh> mesh;
    try {
      mesh = prechecked.readDirectly();
    } catch (const std::bad_alloc&) {
      Fail(path, "out of memory while loading");
    }
    if (mesh) {
      if (prechecked.meshCheck == io::MeshCheck::kValidate) ValidateMesh(*mesh, path);
      return std::move(*mesh);
    }
  }
  // What the precheck kept for the direct read (the OBJ text) is not needed by assimp.
  prechecked = {};

  Mesh mesh = io::ReadWithAssimp(path, options);
  ValidateMesh(mesh, path);
  return mesh;
}

}  // namespace

Mesh LoadModel(const std::string& path, const LoadOptions& options) {
  return Load(path, options, ReaderChoice::kDirectWhereTheyCan);
}

namespace detail {

Mesh LoadModelWithAssimp(const std::string& path, const LoadOptions& options) {
  return Load(path, options, ReaderChoice::kAssimpOnly);
}

}  // namespace detail

}  // namespace fastshade
