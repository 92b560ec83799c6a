// The assimp import: every file its format's reader does not read itself. The file is
// read without post-processing first, so that the raw scene can be checked before the
// steps that trust it run (indices, finite numbers, triangle budget); then its meshes are
// triangulated and merged into one with their node transforms.

#include <assimp/DefaultIOSystem.h>
#include <assimp/MemoryIOWrapper.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cmath>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <new>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "fastshade/error.h"
#include "fastshade/io.h"
#include "fastshade/mesh.h"
#include "geometry/weld.h"
#include "io/ai_vector.h"
#include "io/importers.h"
#include "io/model_reader.h"
#include "io/reader_util.h"

namespace fastshade::io {

namespace {

// assimp's number parser reports the rest of the file: 'Cannot parse string "<text, its
// line breaks as ?>" as a real number: does not start with digit ...'. That is one line
// naming what stood where a number was expected.
std::string ExplainAssimpError(const std::string& why) {
  constexpr std::string_view kHead = "Cannot parse string \"";
  if (why.rfind(kHead, 0) != 0) return why;
  std::string_view rest = std::string_view(why).substr(kHead.size());
  while (!rest.empty() && (rest.front() == '?' || rest.front() == ' ')) rest.remove_prefix(1);
  const size_t end = std::min(rest.find_first_of("?\""), size_t{40});
  const std::string found(rest.substr(0, std::min(end, rest.size())));
  return "malformed file: a number was expected where it has '" + found + "'";
}

using detail::Finite;
using detail::Format3;

// The file system as assimp sees it. An importer opens the files a model names (OBJ's
// mtllib, an IRR scene's meshes, Collada's and FBX's external data, the archive members of
// .zae and .3mf): a file nobody checked must not make a server read /etc/passwd or block on
// a device or a FIFO, so only regular files in the model's directory or below are opened
// for reading (the rule of glTF buffer URIs, src/io/gltf_reader.cc); anything else is
// missing, which the importers handle as a missing file. And the model itself reads as
// `text` where DecodeMarkedText decoded it.
class ModelIOSystem : public Assimp::DefaultIOSystem {
 public:
  ModelIOSystem(const std::string& path, std::optional<std::string> text)
      : model_(std::filesystem::absolute(path).lexically_normal()),
        dir_(model_.parent_path()),
        text_(std::move(text)) {}

  bool Exists(const char* file) const override { return Allowed(file, "rb") && DefaultIOSystem::Exists(file); }

  Assimp::IOStream* Open(const char* file, const char* mode) override {
    if (!Allowed(file, mode)) return nullptr;
    if (text_ && Normal(file) == model_) {
      return new Assimp::MemoryIOStream(reinterpret_cast<const uint8_t*>(text_->data()), text_->size());
    }
    return DefaultIOSystem::Open(file, mode);
  }

 private:
  static std::filesystem::path Normal(const char* file) {
    std::error_code ec;
    std::filesystem::path p = std::filesystem::absolute(file, ec);
    return ec ? std::filesystem::path() : p.lexically_normal();
  }

  bool Allowed(const char* file, const char* mode) const {
    if (file == nullptr || mode == nullptr || std::string_view(mode).find_first_of("wa+") != std::string_view::npos) {
      return false;
    }
    const std::filesystem::path p = Normal(file);
    if (p.empty()) return false;
    const std::filesystem::path rel = p.lexically_relative(dir_);
    if (rel.empty() || *rel.begin() == "..") return false;
    std::error_code ec;
    return std::filesystem::is_regular_file(p, ec);  // follows links: no devices through them
  }

  std::filesystem::path model_, dir_;
  std::optional<std::string> text_;
};

// One mesh reference of a node, with the node's accumulated transform.
struct Instance {
  const aiMesh* mesh;
  aiMatrix4x4 transform;
};

std::vector<Instance> CollectInstances(const aiScene* scene) {
  std::vector<Instance> instances;
  if (scene->mRootNode == nullptr) return instances;
  // Iterative, so a deep hierarchy cannot overflow the stack.
  std::vector<std::pair<const aiNode*, aiMatrix4x4>> stack{{scene->mRootNode, scene->mRootNode->mTransformation}};
  while (!stack.empty()) {
    const auto [node, transform] = stack.back();
    stack.pop_back();
    for (unsigned i = 0; i < node->mNumMeshes; ++i) {
      const unsigned index = node->mMeshes[i];
      if (index < scene->mNumMeshes && scene->mMeshes[index] != nullptr) {
        instances.push_back({scene->mMeshes[index], transform});
      }
    }
    // Children pushed in reverse so they come out in file order.
    for (unsigned i = node->mNumChildren; i-- > 0;) {
      const aiNode* child = node->mChildren[i];
      if (child != nullptr) stack.push_back({child, transform * child->mTransformation});
    }
  }
  return instances;
}

// The raw scene, before post-processing: every index in range (assimp's post-processing
// steps would read out of bounds otherwise), every used coordinate finite, and the
// triangle count (counting instances) within budget. Checking before post-processing
// also means the message is about the file's data, not a derived mesh.
void CheckRawScene(const std::string& path, const aiScene* scene, const LoadOptions& options) {
  uint64_t triangles = 0;
  bool pointsOrLines = false;
  for (const Instance& inst : CollectInstances(scene)) {
    const aiMesh* mesh = inst.mesh;
    uint64_t meshTriangles = 0;
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      // assimp's post-processing aborts the process on a face without indices (a PLY list
      // of length 0: tests/data/bad/zero_index_face.ply, docs/ROBUSTNESS.md).
      if (face.mNumIndices == 0) Fail(path, "face " + Str(f) + " has no vertex indices");
      if (face.mNumIndices >= 3) meshTriangles += face.mNumIndices - 2;
      pointsOrLines = pointsOrLines || face.mNumIndices < 3;
      for (unsigned k = 0; k < face.mNumIndices; ++k) {
        if (face.mIndices[k] >= mesh->mNumVertices) {
          Fail(path, "face " + Str(f) + " has vertex index " + Str(face.mIndices[k]) + " out of range (" +
                         Str(mesh->mNumVertices) + " vertices)");
        }
      }
    }
    if (meshTriangles == 0) continue;  // points and lines: skipped, so not checked
    if (mesh->mVertices == nullptr) Fail(path, "mesh without vertex positions");
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      if (!Finite(mesh->mVertices[v])) {
        Fail(path, "vertex with non-finite coordinates " + Format3(mesh->mVertices[v]));
      }
    }
    triangles += meshTriangles;
  }
  if (triangles == 0) {
    Fail(path,
         pointsOrLines ? "contains no triangles, only points or lines (which are not drawn)" : "contains no triangles");
  }
  CheckTriangleBudget(path, triangles, options);
}

// File normals are used only when every one of them is finite and non-zero; otherwise
// (e.g. the all-zero facet normals many STL writers emit) the mesh gets computed normals.
bool UsableNormals(const aiMesh* mesh) {
  if (mesh->mNormals == nullptr) return false;
  for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
    const aiVector3D& n = mesh->mNormals[v];
    if (!Finite(n) || !(n.SquareLength() > 1e-24f)) return false;
  }
  return true;
}

// `from`'s vertices and triangles (and their materials) after `to`'s.
void Append(Mesh& to, const Mesh& from) {
  const auto base = static_cast<uint32_t>(to.positions.size());
  to.positions.insert(to.positions.end(), from.positions.begin(), from.positions.end());
  to.normals.insert(to.normals.end(), from.normals.begin(), from.normals.end());
  to.indices.reserve(to.indices.size() + from.indices.size());
  for (uint32_t i : from.indices) to.indices.push_back(base + i);
  to.triangle_materials.insert(to.triangle_materials.end(), from.triangle_materials.begin(),
                               from.triangle_materials.end());
  to.colors.insert(to.colors.end(), from.colors.begin(), from.colors.end());
}

bool FiniteColor(const aiColor4D& c) { return std::isfinite(c.r) && std::isfinite(c.g) && std::isfinite(c.b); }

// A material of the file as fastshade's Blinn-Phong (docs/scene-format.md, "Materials from
// model files"): the base colour (glTF's PBR, where the importer gives one) or else the
// diffuse colour as both ambient and diffuse, the specular colour (times the specular
// strength) and exponent where the file has them, the default material's otherwise.
// nullopt for the stand-ins assimp makes for a file without materials (named
// AI_DEFAULT_MATERIAL_NAME, or with no name: the PLY and STL importers' white), and for a
// material without a diffuse or base colour: the model's material applies there.
std::optional<Material> FileMaterial(const aiMaterial* material) {
  if (material == nullptr) return std::nullopt;
  aiString name;
  if (material->Get(AI_MATKEY_NAME, name) != AI_SUCCESS || name.length == 0 ||
      std::string_view(name.C_Str()) == AI_DEFAULT_MATERIAL_NAME)
    return std::nullopt;
  aiColor4D color;
  Material m;
  if (material->Get(AI_MATKEY_BASE_COLOR, color) == AI_SUCCESS && FiniteColor(color)) {
  } else if (material->Get(AI_MATKEY_COLOR_DIFFUSE, color) == AI_SUCCESS && FiniteColor(color)) {
  } else {
    return std::nullopt;
  }
  const auto unit = [](float v) { return std::clamp(v, 0.0f, 1.0f); };
  m.diffuse = m.ambient = {unit(color.r), unit(color.g), unit(color.b)};
  float strength = 1.0f;
  if (material->Get(AI_MATKEY_SHININESS_STRENGTH, strength) != AI_SUCCESS || !std::isfinite(strength) || strength < 0)
    strength = 1.0f;
  if (material->Get(AI_MATKEY_COLOR_SPECULAR, color) == AI_SUCCESS && FiniteColor(color))
    m.specular = {unit(color.r * strength), unit(color.g * strength), unit(color.b * strength)};
  float shininess = 0;
  // An exponent under 1 is a file's "unset" (OBJ's Ns 0, 3DS's 0), not a flat highlight.
  if (material->Get(AI_MATKEY_SHININESS, shininess) == AI_SUCCESS && std::isfinite(shininess) && shininess >= 1.0f)
    m.shininess = std::min(shininess, 4096.0f);
  return m;
}

Mesh MergeInstances(const std::string& path, const aiScene* scene, const LoadOptions& options) {
  // Meshes with usable file normals go to `withNormals`; the rest to `computed`, which is
  // smoothed as one surface so a model split into several meshes (per material in OBJ)
  // has no shading seams where the parts meet.
  Mesh withNormals, computed;
  MaterialSlots slots(scene->mNumMaterials,
                      [scene](uint64_t m) { return FileMaterial(scene->mMaterials[m]); });
  const std::vector<Instance> instances = CollectInstances(scene);
  // Vertex colours (the first set): where one triangle mesh has them, every vertex gets a
  // colour, its own times its material's diffuse colour (the file's, else white), or the
  // material's diffuse colour (the file's, else the default's) for a mesh without them.
  bool anyColors = false;
  for (const Instance& inst : instances)
    anyColors = anyColors || ((inst.mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) && inst.mesh->HasVertexColors(0));
  for (const Instance& inst : instances) {
    const aiMesh* mesh = inst.mesh;
    // SortByPType left each mesh one primitive type; points and lines are skipped.
    if ((mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) == 0) continue;
    const aiMatrix3x3 linear(inst.transform);
    const float det = linear.Determinant();
    // A singular transform flattens the mesh; its normals cannot be carried over.
    const bool invertible = std::isfinite(det) && det != 0.0f;
    const bool keepNormals = invertible && UsableNormals(mesh);
    aiMatrix3x3 normalMatrix = linear;
    if (keepNormals) normalMatrix.Inverse().Transpose();
    // A mirroring transform turns counter-clockwise into clockwise; swap two corners so
    // the front face stays front (what glTF prescribes for negative determinants).
    const bool flip = det < 0.0f;

    Mesh& target = keepNormals ? withNormals : computed;
    if (target.positions.size() + mesh->mNumVertices > UINT32_MAX) {
      Fail(path, "too many vertices for 32-bit indices");
    }
    const auto base = static_cast<uint32_t>(target.positions.size());
    target.positions.reserve(target.positions.size() + mesh->mNumVertices);
    if (anyColors) {
      const std::optional<Material> material =
          mesh->mMaterialIndex < scene->mNumMaterials ? FileMaterial(scene->mMaterials[mesh->mMaterialIndex]) : std::nullopt;
      const bool own = mesh->HasVertexColors(0);
      const Vec3 tint = material ? material->diffuse : own ? Vec3{1, 1, 1} : Material{}.diffuse;
      const auto unit = [](float v) { return std::isfinite(v) ? std::clamp(v, 0.0f, 1.0f) : 1.0f; };
      for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
        const aiColor4D c = own ? mesh->mColors[0][v] : aiColor4D(1, 1, 1, 1);
        target.colors.emplace_back(unit(c.r) * tint.x, unit(c.g) * tint.y, unit(c.b) * tint.z);
      }
    }
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D p = inst.transform * mesh->mVertices[v];
      target.positions.emplace_back(p.x, p.y, p.z);
      if (keepNormals) {
        aiVector3D n = normalMatrix * mesh->mNormals[v];
        const float len = n.Length();
        n = len > 0.0f ? n / len : aiVector3D(0, 1, 0);
        target.normals.emplace_back(n.x, n.y, n.z);
      }
    }
    target.indices.reserve(target.indices.size() + 3 * size_t{mesh->mNumFaces});
    const uint16_t material = slots.Slot(mesh->mMaterialIndex);  // the default's where out of range
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;
      target.triangle_materials.push_back(material);
      for (unsigned k = 0; k < 3; ++k) {
        const unsigned index = face.mIndices[flip && k > 0 ? 3 - k : k];
        if (index >= mesh->mNumVertices) {
          Fail(path, "face " + Str(f) + " has vertex index " + Str(index) + " out of range (" +
                         Str(mesh->mNumVertices) + " vertices)");
        }
        target.indices.push_back(base + index);
      }
    }
  }
  // Transformed positions can overflow (a huge scale); catch that before smoothing.
  for (const Vec3& p : computed.positions) {
    if (!Finite(aiVector3D(p.x, p.y, p.z))) {
      Fail(path,
           "vertex with non-finite coordinates " + Format3(aiVector3D(p.x, p.y, p.z)) + " after its node transform");
    }
  }
  if (!computed.indices.empty()) {
    ComputeSmoothNormals(computed, options.crease_angle_deg);
  }
  Mesh merged;
  if (withNormals.indices.empty()) {
    merged = std::move(computed);
  } else {
    merged =
        JoinIdenticalVertices({withNormals.positions, withNormals.indices, withNormals.normals, withNormals.indices});
    merged.triangle_materials = std::move(withNormals.triangle_materials);  // the weld keeps the triangles' order
    if (!withNormals.colors.empty()) {
      // Welded by position and normal; split again where the corners' colours differ.
      std::vector<Vec3> cornerColors(withNormals.indices.size());
      for (size_t c = 0; c < cornerColors.size(); ++c) cornerColors[c] = withNormals.colors[withNormals.indices[c]];
      detail::SplitVerticesByCornerColor(merged, cornerColors);
    }
    Append(merged, computed);
  }
  slots.Finish(merged);
  return merged;
}

}  // namespace

namespace importers {

Mesh ReadWithAssimp(const std::string& path, const LoadOptions& options) {
  // No DefaultLogger is created: assimp then logs to its NullLogger, so nothing but our
  // error reaches stdout/stderr.
  Assimp::Importer importer;
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = nullptr;
  try {
    importer.SetIOHandler(new ModelIOSystem(path, DecodeMarkedText(path)));  // it owns it
    // Read without post-processing first, so the raw data can be checked before the
    // steps that trust it run.
    scene = importer.ReadFile(path, 0);
    if (scene == nullptr) {
      const std::string why = ExplainAssimpError(OneLine(importer.GetErrorString()));
      // assimp's wording when every importer's format sniffing refused the file.
      if (why.empty() || why.find("No suitable reader found") != std::string::npos) {
        Fail(path,
             "malformed file: assimp cannot read it as " + std::filesystem::path(path).extension().string().substr(1));
      }
      Fail(path, why);
    }
    CheckRawScene(path, scene, options);
    // A mesh without faces (an empty `solid` of an ASCII STL after a full one) has no
    // primitive type, which assimp's post-processing refuses the whole file for ("Mesh with
    // invalid primitive type"). It holds nothing to draw: marked as points, it is removed
    // with them (AI_CONFIG_PP_SBP_REMOVE).
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
      aiMesh* mesh = scene->mMeshes[m];
      if (mesh != nullptr && mesh->mNumFaces == 0 && mesh->mPrimitiveTypes == 0) {
        mesh->mPrimitiveTypes = aiPrimitiveType_POINT;
      }
    }
    // Deliberately no aiProcess_GenNormals/GenSmoothNormals: ComputeSmoothNormals is ours.
    // Nor aiProcess_JoinIdenticalVertices: far too slow on big meshes, and both of our
    // paths weld vertices themselves (JoinIdenticalVertices in MergeInstances,
    // ComputeSmoothNormals).
    scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_SortByPType);
    if (scene == nullptr) Fail(path, OneLine(importer.GetErrorString()));
  } catch (const Error&) {
    throw;
  } catch (const std::bad_alloc&) {
    Fail(path, "out of memory while loading");
  } catch (const std::exception& e) {
    Fail(path, OneLine(e.what()));
  }

  Mesh mesh = MergeInstances(path, scene, options);
  if (mesh.indices.empty()) Fail(path, "contains no triangles");
  return mesh;
}

bool AssimpMayOpen(const std::string& model, const std::string& file) {
  const ModelIOSystem files(model, std::nullopt);
  return files.Exists(file.c_str());
}

}  // namespace importers

}  // namespace fastshade::io
