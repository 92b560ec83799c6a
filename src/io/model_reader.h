// The model readers behind LoadModel: one per format, each in a file of its own
// (io/obj_reader.cc, io/ply_reader.cc, io/stl_reader.cc, io/gltf_reader.cc), and one
// for every other format assimp reads (io/assimp_formats.cc). A reader
// prechecks its files for what assimp trusts or misreads (counts in headers, truncation,
// malformed numbers) and may read a file itself; whatever it does not read goes to the
// assimp import (io/assimp_reader.cc). io/model_loader.cc picks the reader by extension
// and does the work they share (the file checks, the choice of path, the validation).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "fastshade/io.h"
#include "fastshade/mesh.h"

namespace fastshade::io {

// Whether the loader runs ValidateMesh over the mesh of a reader's own read.
enum class MeshCheck {
  kValidate,
  // Valid by construction: indices are the reader's own, positions checked finite, normals
  // unit or smooth. The renderer validates every scene it is given anyway, and the tests
  // hold such a reader to the assimp path's mesh, which is validated.
  kValidByConstruction,
};

// What a precheck leaves to the load.
struct Prechecked {
  // The reader's own read of the file, with what the precheck found (a count, the text);
  // empty when assimp reads the file. It may return nullopt to hand the file to assimp
  // after all, which then also words the errors.
  std::function<std::optional<Mesh>()> readDirectly;
  MeshCheck meshCheck = MeshCheck::kValidate;
};

struct ModelReader {
  // The file name extensions the reader takes: lower case, with the dot.
  std::span<const std::string_view> extensions;
  // Checks the cheap format-level facts before anything allocates for the file's claims;
  // throws Error ("PATH: problem"). A reader that reads every file itself does its work
  // in the returned readDirectly; one that leaves every file to assimp returns {}.
  Prechecked (*precheck)(const std::string& path, const LoadOptions& options);
};

// In the order the loader tries them and its message lists their extensions. Each is
// defined constinit in its file, so the loader's table of them (model_loader.cc) is
// complete before any code runs. A new reader is a file defining one more of these and a
// line in that table.
extern const ModelReader kObjReader;   // io/obj_reader.cc
extern const ModelReader kPlyReader;   // io/ply_reader.cc
extern const ModelReader kStlReader;   // io/stl_reader.cc
extern const ModelReader kGltfReader;  // io/gltf_reader.cc
extern const ModelReader kGlbReader;   // io/gltf_reader.cc

// Every other extension the installed assimp imports goes to this reader, after the
// direct readers' table (io/assimp_formats.cc): its `extensions` span is empty, since
// assimp's list is known only at run time.
extern const ModelReader kAssimpReader;
// The extensions assimp imports (Assimp::Importer::GetExtensionList): lower case, with
// the dot, sorted; built on first use.
const std::vector<std::string>& AssimpExtensions();
// "5.2.5".
std::string AssimpVersion();

// The assimp import of a prechecked file, its scene checked before post-processing and its
// meshes merged with their node transforms (io/assimp_reader.cc); throws Error. The
// caller validates the mesh.
Mesh ReadWithAssimp(const std::string& path, const LoadOptions& options);

// The OBJ precheck before the parallel reader (io/obj_reader.cc), on the file's text:
// throws the OBJ messages, and returns the tinyobjloader read for a plain file, else {}
// (assimp). The OBJ reader falls back on it for every file the parallel reader does not
// take.
Prechecked PrecheckObjSerial(const std::string& path, std::string text, const LoadOptions& options);

}  // namespace fastshade::io

// The direct readers and the assimp-only load, for the tests and measurements that hold
// the direct readers to the assimp path.
namespace fastshade::detail {

// Loads a binary STL whose size the caller has checked against its header count
// (`triangles`, non-zero and within options.max_triangles); throws Error ("PATH:
// problem"). With computed normals, the same mesh, bit for bit, as LoadModelWithAssimp
// gives for the file; with facet normals, the same corners (every corner's position and
// normal bits), each corner a vertex of its own.
Mesh LoadBinaryStl(const std::string& path, uint32_t triangles, const LoadOptions& options);

// Loads an OBJ file whose text (`data`) the OBJ precheck has already checked (text only,
// complete lines, indices in range, finite coordinates, within the triangle budget) and
// found plain: faces of 3 or 4 corners, no line continuations, no repeated object or
// group names, three plain decimals per v and vn line. Gives the mesh the assimp path
// gives for the file, bit for bit (same floats, triangles in the same order, the same
// triangulation of quads, the same welds and normals). Returns nullopt when the file uses
// something this reader does not reproduce (normals on some corners only, an unusable
// normal, an index out of range, no triangles): the caller then uses assimp, which also
// words the errors.
std::optional<Mesh> LoadObjWithTinyobj(const std::string& path, const std::string& data,
                                       const LoadOptions& options);

// The parallel OBJ reader (io/obj_reader.cc) on a file's text (a UTF-8 byte order mark
// already removed), which must end in a line feed or be followed by a readable byte that
// is not part of a number (the NUL of a std::string, a map's zero padding): the mesh
// LoadObjWithTinyobj gives after the serial precheck passes the text, bit for bit, for
// the files it takes; nullopt for every other file, broken ones included, which the
// caller then hands to io::PrecheckObjSerial.
std::optional<Mesh> LoadObjParallel(std::string_view text, const LoadOptions& options);

// The OBJ path before the parallel reader, for the tests and measurements that compare
// the two: the serial precheck, then tinyobjloader or assimp, then ValidateMesh; throws
// Error as LoadModel does (the file is expected to exist).
Mesh LoadObjSerial(const std::string& path, const LoadOptions& options = {});

// Loads a glTF 2.0 file (.gltf or .glb) that the glTF precheck has passed: the default
// scene's triangles with their node transforms, its accessors read in place and checked
// against the bytes that are there (io/gltf_mesh.cc); throws Error ("PATH: problem").
// Gives the mesh the assimp path gives for the file, bit for bit, where both read it the
// same way. Returns nullopt for a file that is not glTF 2 (asset.version other than 2.x,
// a version 1 GLB): assimp's glTF 1 importer reads those, and LoadModelWithAssimp every
// glTF file.
std::optional<Mesh> LoadGltf(const std::string& path, const LoadOptions& options);

// Whether the assimp import of `model` may open `file` (a file the model names): a regular
// file in the model's directory or below, for reading.
bool AssimpMayOpen(const std::string& model, const std::string& file);

// LoadModel without the direct readers (binary STL, plain OBJ): every format goes
// through assimp, after the same prechecks.
Mesh LoadModelWithAssimp(const std::string& path, const LoadOptions& options = {});

}  // namespace fastshade::detail
