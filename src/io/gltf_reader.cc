// glTF 2.0, as JSON (.gltf) and as binary (.glb). assimp checks accessors against buffers
// itself, but a cut-off file only gets "no suitable reader found" (its glTF readers refuse
// it in their format sniffing), so the precheck checks the container for a message that
// says what is wrong, and what assimp's importer would trust (buffer URIs, the accessors
// of every primitive). Then the file is read directly (detail::LoadGltf, io/gltf_mesh.cc);
// only a file that is not glTF 2 (glTF 1.0) goes on to assimp.

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "fastshade/io.h"
#include "io/model_reader.h"
#include "io/reader_util.h"

namespace fastshade::io {

namespace {

// External buffers must lie in the model's directory or below it: a file that nobody
// checked must not make a server read /etc/passwd or a device as vertex data. (Data URIs
// are inline; images are never read by fastshade.)
void CheckBufferUris(const std::string& path, const nlohmann::json& doc) {
  if (!doc.is_object() || !doc.contains("buffers") || !doc["buffers"].is_array()) return;
  for (const auto& buffer : doc["buffers"]) {
    if (!buffer.is_object() || !buffer.contains("uri") || !buffer["uri"].is_string()) continue;
    const std::string uri = buffer["uri"].get<std::string>();
    if (uri.rfind("data:", 0) == 0) continue;
    const std::filesystem::path p(uri);
    bool escapes = p.is_absolute() || uri.find(':') != std::string::npos ||
                   uri.find('\\') != std::string::npos;
    for (const auto& part : p) escapes = escapes || part == "..";
    if (escapes) {
      Fail(path, "buffer uri '" + OneLine(uri) + "' points outside the model's directory");
    }
  }
}

// assimp's glTF 2 importer dereferences missing or out-of-range accessors (a primitive
// without POSITION crashes it: docs/ROBUSTNESS.md), so every accessor a primitive names
// is checked here first.
void CheckPrimitives(const std::string& path, const nlohmann::json& doc) {
  if (!doc.is_object() || !doc.contains("meshes")) return;
  const size_t accessors =
      doc.contains("accessors") && doc["accessors"].is_array() ? doc["accessors"].size() : 0;
  auto validAccessor = [&](const nlohmann::json& v) {
    return v.is_number_unsigned() && v.get<uint64_t>() < accessors;
  };
  const nlohmann::json& meshes = doc["meshes"];
  if (!meshes.is_array()) Fail(path, "glTF 'meshes' is not an array");
  for (size_t m = 0; m < meshes.size(); ++m) {
    const nlohmann::json& mesh = meshes[m];
    if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) {
      Fail(path, "glTF mesh " + Str(m) + " has no primitives array");
    }
    const nlohmann::json& primitives = mesh["primitives"];
    for (size_t p = 0; p < primitives.size(); ++p) {
      const nlohmann::json& prim = primitives[p];
      const std::string where = "glTF mesh " + Str(m) + " primitive " + Str(p);
      if (!prim.is_object() || !prim.contains("attributes") || !prim["attributes"].is_object()) {
        Fail(path, where + " has no attributes");
      }
      const nlohmann::json& attributes = prim["attributes"];
      if (!attributes.contains("POSITION")) Fail(path, where + " has no POSITION attribute");
      for (const auto& [name, index] : attributes.items()) {
        if (!validAccessor(index))
          Fail(path, where + " attribute " + OneLine(name) + " names no valid accessor");
      }
      if (prim.contains("indices") && !validAccessor(prim["indices"])) {
        Fail(path, where + " indices name no valid accessor");
      }
    }
  }
}

// The direct read; it hands back to assimp what is not glTF 2.
Prechecked ReadDirectly(const std::string& path, const LoadOptions& options) {
  return {[path, options] { return detail::LoadGltf(path, options); }};
}

Prechecked PrecheckGlb(const std::string& path, const LoadOptions& options) {
  const uint64_t size = std::filesystem::file_size(path);
  const std::string head = ReadBytes(path, 12);
  if (head.size() < 12 || head.compare(0, 4, "glTF") != 0) {
    Fail(path, "not a GLB file (no 'glTF' magic)");
  }
  uint32_t length;
  std::memcpy(&length, head.data() + 8, 4);
  if (length != size) {
    Fail(path, std::string(length > size ? "truncated" : "malformed") + " GLB: header says " +
                   Str(length) + " bytes, the file has " + Str(size));
  }
  // The JSON chunk comes first; assimp reports its own errors, we only look at the URIs.
  const std::string chunk = ReadBytes(path, 20);
  uint32_t jsonLength = 0;
  if (chunk.size() == 20) std::memcpy(&jsonLength, chunk.data() + 12, 4);
  if (chunk.size() == 20 && chunk.compare(16, 4, "JSON") == 0 &&
      20 + uint64_t{jsonLength} <= size) {
    const std::string json = ReadBytes(path, 20 + size_t{jsonLength}).substr(20);
    const nlohmann::json doc = nlohmann::json::parse(json, nullptr, /*allow_exceptions=*/false);
    CheckBufferUris(path, doc);
    CheckPrimitives(path, doc);
  }
  return ReadDirectly(path, options);
}

Prechecked PrecheckGltf(const std::string& path, const LoadOptions& options) {
  const std::string text = ReadBytes(path);
  // accept() validates without building a document; parse() only to explain a failure.
  if (nlohmann::json::accept(text)) {
    const nlohmann::json doc = nlohmann::json::parse(text);
    CheckBufferUris(path, doc);
    CheckPrimitives(path, doc);
    return ReadDirectly(path, options);
  }
  try {
    [[maybe_unused]] const auto doc = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    std::string why = e.what();
    const size_t bracket = why.find("] ");
    if (why.rfind("[json.exception", 0) == 0 && bracket != std::string::npos) {
      why = why.substr(bracket + 2);
    }
    Fail(path, "malformed glTF JSON: " + OneLine(why));
  }
  Fail(path, "malformed glTF JSON");
}

constexpr std::string_view kGltfExtensions[] = {".gltf"};
constexpr std::string_view kGlbExtensions[] = {".glb"};

}  // namespace

constinit const ModelReader kGltfReader = {kGltfExtensions, PrecheckGltf};
constinit const ModelReader kGlbReader = {kGlbExtensions, PrecheckGlb};

}  // namespace fastshade::io
