// LoadModel: picks the reader for the file's extension (io/model_reader.h) and does what
// every format shares. assimp trusts counts in file headers (a PLY claiming 10^9 vertices
// makes it allocate for all of them), accepts some truncated or garbage files as
// valid-but-smaller models, and reports some problems only as structural validation
// failures. So before assimp sees a file its reader checks the cheap, format-level facts
// (size against header counts, text-ness, complete last lines), and after it the assimp
// reader checks the scene (indices, finite numbers, triangle budget). A reader that can
// read a file itself (binary STL, plain OBJ) does so instead of assimp. An extension no
// direct reader takes goes to assimp when the installed assimp imports it
// (io/assimp_formats.cc).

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

// The direct readers, tried first; then assimp's other formats (io::kAssimpReader).
constexpr const io::ModelReader* kReaders[] = {&io::kObjReader, &io::kPlyReader, &io::kStlReader,
                                               &io::kGltfReader, &io::kGlbReader};

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool EndsWith(std::string_view s, std::string_view end) {
  return s.size() >= end.size() && s.substr(s.size() - end.size()) == end;
}

const io::ModelReader* ReaderFor(const std::string& path) {
  const std::string ext = Lower(std::filesystem::path(path).extension().string());
  for (const io::ModelReader* reader : kReaders) {
    for (const std::string_view known : reader->extensions) {
      if (ext == known) return reader;
    }
  }
  if (ext.empty()) return nullptr;
  // By the end of the name, not the last extension: assimp lists some of two parts
  // (Ogre's ".mesh.xml").
  const std::string name = Lower(std::filesystem::path(path).filename().string());
  for (const std::string& known : io::AssimpExtensions()) {
    if (EndsWith(name, known) && name.size() > known.size()) return &io::kAssimpReader;
  }
  return nullptr;
}

Mesh Load(const std::string& path, const LoadOptions& options, ReaderChoice choice) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) Fail(path, "no such file");
  if (std::filesystem::is_directory(status)) Fail(path, "is a directory, not a model file");
  // A FIFO or a device would block the read or never end it.
  if (!std::filesystem::is_regular_file(status)) Fail(path, "is not a regular file (a FIFO, device or socket)");

  const io::ModelReader* reader = ReaderFor(path);
  if (reader == nullptr) {
    const std::string ext = std::filesystem::path(path).extension().string();
    // The list is long (every format of assimp's), so the message names where to find it.
    Fail(path, (ext.empty() ? std::string("no file extension")
                            : "unknown model format '" + ext + "'") +
                   " (`fastshade formats` lists the extensions LoadModel takes)");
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

std::vector<ModelFormat> ModelFormats() {
  std::vector<ModelFormat> formats;
  for (const io::ModelReader* reader : kReaders) {
    for (const std::string_view ext : reader->extensions) {
      formats.push_back({std::string(ext), ModelFormat::Reader::kOwn});
    }
  }
  for (const std::string& ext : io::AssimpExtensions()) {
    const bool taken = std::any_of(formats.begin(), formats.end(),
                                   [&](const ModelFormat& f) { return f.extension == ext; });
    if (!taken) formats.push_back({ext, ModelFormat::Reader::kAssimp});
  }
  return formats;
}

std::string AssimpVersion() { return io::AssimpVersion(); }

Mesh LoadModel(const std::string& path, const LoadOptions& options) {
  return Load(path, options, ReaderChoice::kDirectWhereTheyCan);
}

namespace detail {

Mesh LoadModelWithAssimp(const std::string& path, const LoadOptions& options) {
  return Load(path, options, ReaderChoice::kAssimpOnly);
}

}  // namespace detail

}  // namespace fastshade
