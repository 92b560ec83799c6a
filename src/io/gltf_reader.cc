// glTF 2.0, as JSON (.gltf) and as binary (.glb). assimp checks accessors against buffers
// itself, but a cut-off file only gets "no suitable reader found" (its glTF readers refuse
// it in their format sniffing), so the precheck checks the container for a message that
// says what is wrong, and what assimp's importer would trust (buffer URIs, the accessors
// of every primitive, by glTF 2's rules or glTF 1.0's). Then the file is read directly
// (detail::LoadGltf, io/gltf_mesh.cc); only a file that is not glTF 2 (glTF 1.0) goes on
// to assimp's glTF 1 importer.

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <initializer_list>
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
  // An array in glTF 2, an object keyed by id in glTF 1.0: the values either way.
  if (!doc.is_object() || !doc.contains("buffers") || !doc["buffers"].is_structured()) return;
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

// glTF 1.0 names its objects by string ids (meshes, accessors are objects keyed by id).
// assimp's glTF 1 importer reads these files; its lookups of a missing id throw, but a
// primitive without POSITION is as much a mesh without positions there as in glTF 2, so
// the same facts are checked, with ids for indices.
void CheckPrimitivesV1(const std::string& path, const nlohmann::json& doc) {
  if (!doc.contains("meshes")) return;
  const nlohmann::json& meshes = doc["meshes"];
  if (!meshes.is_object()) Fail(path, "glTF 1.0 'meshes' is not an object");
  const bool haveAccessors = doc.contains("accessors") && doc["accessors"].is_object();
  auto validAccessor = [&](const nlohmann::json& v) {
    return v.is_string() && haveAccessors && doc["accessors"].contains(v.get<std::string>());
  };
  for (const auto& [id, mesh] : meshes.items()) {
    if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) {
      Fail(path, "glTF mesh '" + OneLine(id) + "' has no primitives array");
    }
    const nlohmann::json& primitives = mesh["primitives"];
    for (size_t p = 0; p < primitives.size(); ++p) {
      const nlohmann::json& prim = primitives[p];
      const std::string where = "glTF mesh '" + OneLine(id) + "' primitive " + Str(p);
      if (!prim.is_object() || !prim.contains("attributes") || !prim["attributes"].is_object()) {
        Fail(path, where + " has no attributes");
      }
      const nlohmann::json& attributes = prim["attributes"];
      if (!attributes.contains("POSITION")) Fail(path, where + " has no POSITION attribute");
      for (const auto& [name, accessor] : attributes.items()) {
        if (!validAccessor(accessor))
          Fail(path, where + " attribute " + OneLine(name) + " names no valid accessor");
      }
      if (prim.contains("indices") && !validAccessor(prim["indices"])) {
        Fail(path, where + " indices name no valid accessor");
      }
    }
  }
}

bool IsNumbers(const nlohmann::json& v, size_t n) {
  if (!v.is_array() || v.size() != n) return false;
  for (const auto& x : v) {
    if (!x.is_number()) return false;
  }
  return true;
}

// assimp's glTF 2 importer refuses a whole file for a material member of the wrong type
// (a string where a number is due). Here such a file's mesh loads; each such material costs
// a warning that names its first wrong member, so that what the reader skips is said, not
// hidden.
void WarnAboutMaterials(const std::string& path, const nlohmann::json& doc,
                        const LoadOptions& options) {
  if (!doc.is_object() || !doc.contains("materials")) return;
  const nlohmann::json& materials = doc["materials"];
  if (!materials.is_array()) {
    Warn(path, "glTF 'materials' is not an array (ignored: the default material is used)", options);
    return;
  }
  // A member's key, the test of its type and the type in words.
  struct Member {
    const char* key;
    bool (*ok)(const nlohmann::json&);
    const char* what;
  };
  // The first member of `object` (named with `prefix` in the message) of the wrong type.
  auto firstWrong = [](const nlohmann::json& object, const std::string& prefix,
                       std::initializer_list<Member> members) -> std::string {
    for (const Member& member : members) {
      if (object.contains(member.key) && !member.ok(object[member.key])) {
        return "'" + prefix + member.key + "' is not " + member.what;
      }
    }
    return "";
  };
  auto isNumber = [](const nlohmann::json& v) { return v.is_number(); };
  auto isUint = [](const nlohmann::json& v) { return v.is_number_unsigned(); };
  auto isString = [](const nlohmann::json& v) { return v.is_string(); };
  auto isBool = [](const nlohmann::json& v) { return v.is_boolean(); };
  // extensions: an object of objects (KHR_texture_transform, KHR_materials_*).
  auto isExtensions = [](const nlohmann::json& v) {
    if (!v.is_object()) return false;
    for (const auto& [name, extension] : v.items()) {
      if (!extension.is_object()) return false;
    }
    return true;
  };
  auto isColor4 = [](const nlohmann::json& v) { return IsNumbers(v, 4); };
  auto isColor3 = [](const nlohmann::json& v) { return IsNumbers(v, 3); };
  // A textureInfo: its members' types, then the index it must have.
  auto textureProblem = [&](const nlohmann::json& v, const std::string& name) -> std::string {
    if (!v.is_object()) return "'" + name + "' is not an object";
    std::string wrong = firstWrong(v, name + ".",
                                   {{"index", isUint, "an unsigned integer"},
                                    {"texCoord", isUint, "an unsigned integer"},
                                    {"scale", isNumber, "a number"},
                                    {"strength", isNumber, "a number"},
                                    {"extensions", isExtensions, "an object of objects"}});
    if (wrong.empty() && !v.contains("index")) wrong = "'" + name + "' has no texture index";
    return wrong;
  };
  for (size_t m = 0; m < materials.size(); ++m) {
    const nlohmann::json& material = materials[m];
    std::string wrong;
    if (!material.is_object()) {
      wrong = "it is not an object";
    } else {
      wrong = firstWrong(material, "",
                         {{"name", isString, "a string"},
                          {"emissiveFactor", isColor3, "an array of 3 numbers"},
                          {"alphaMode", isString, "a string"},
                          {"alphaCutoff", isNumber, "a number"},
                          {"doubleSided", isBool, "a boolean"},
                          {"extensions", isExtensions, "an object of objects"}});
      if (wrong.empty() && material.contains("pbrMetallicRoughness")) {
        const nlohmann::json& pbr = material["pbrMetallicRoughness"];
        if (!pbr.is_object()) {
          wrong = "'pbrMetallicRoughness' is not an object";
        } else {
          wrong = firstWrong(pbr, "pbrMetallicRoughness.",
                             {{"baseColorFactor", isColor4, "an array of 4 numbers"},
                              {"metallicFactor", isNumber, "a number"},
                              {"roughnessFactor", isNumber, "a number"},
                              {"extensions", isExtensions, "an object of objects"}});
          for (const char* t : {"baseColorTexture", "metallicRoughnessTexture"}) {
            if (wrong.empty() && pbr.contains(t)) {
              wrong = textureProblem(pbr[t], std::string("pbrMetallicRoughness.") + t);
            }
          }
        }
      }
      for (const char* t : {"normalTexture", "occlusionTexture", "emissiveTexture"}) {
        if (wrong.empty() && material.contains(t)) wrong = textureProblem(material[t], t);
      }
    }
    if (!wrong.empty()) {
      // The reader takes what it reads of the material (its base colour where that is
      // well typed, else the default material): io/gltf_mesh.cc, ReadMaterial.
      Warn(path, "glTF material " + Str(m) + ": " + wrong + " (ignored)", options);
    }
  }
}

// What LoadGltf reads itself (asset.version 2.x) is checked as glTF 2; everything else
// (glTF 1.0, which may have no asset at all) goes to assimp's glTF 1 importer and is
// checked as glTF 1.
void CheckDocument(const std::string& path, const nlohmann::json& doc, const LoadOptions& options) {
  CheckBufferUris(path, doc);
  bool version2 = false;
  if (doc.is_object() && doc.contains("asset") && doc["asset"].is_object() &&
      doc["asset"].contains("version") && doc["asset"]["version"].is_string()) {
    const std::string version = doc["asset"]["version"].get<std::string>();
    version2 = !version.empty() && version[0] == '2';
  }
  if (version2 || !doc.is_object()) {
    CheckPrimitives(path, doc);
    WarnAboutMaterials(path, doc, options);
  } else {
    CheckPrimitivesV1(path, doc);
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
  // The JSON comes first: in GLB 2 the first chunk (length, "JSON"); in GLB 1
  // (KHR_binary_glTF) the content (length, format 0). assimp reports its own errors; we
  // look at the URIs and the primitives.
  const std::string chunk = ReadBytes(path, 20);
  uint32_t version = 0, jsonLength = 0, format = 1;
  if (chunk.size() == 20) {
    std::memcpy(&version, chunk.data() + 4, 4);
    std::memcpy(&jsonLength, chunk.data() + 12, 4);
    std::memcpy(&format, chunk.data() + 16, 4);
  }
  const bool json = version == 1 ? format == 0 : chunk.size() == 20 && chunk.compare(16, 4, "JSON") == 0;
  if (json && 20 + uint64_t{jsonLength} <= size) {
    const std::string text = ReadBytes(path, 20 + size_t{jsonLength}).substr(20);
    const nlohmann::json doc = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
    CheckDocument(path, doc, options);
  }
  return ReadDirectly(path, options);
}

Prechecked PrecheckGltf(const std::string& path, const LoadOptions& options) {
  const std::string text = ReadBytes(path);
  // accept() validates without building a document; parse() only to explain a failure.
  if (nlohmann::json::accept(text)) {
    const nlohmann::json doc = nlohmann::json::parse(text);
    CheckDocument(path, doc, options);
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
