#pragma once
// Internal to the library: the OBJ reader built on tinyobjloader (io/obj_reader.cc).

#include <optional>
#include <string>

#include "fastshade/io.h"
#include "fastshade/mesh.h"

namespace fastshade::detail {

// Loads an OBJ file whose text (`data`) PrecheckObj has already checked (text only,
// complete lines, indices in range, finite coordinates, within the triangle budget) and
// found plain: faces of 3 or 4 corners, no line continuations, no repeated object or
// group names, three plain decimals per v and vn line. Gives the mesh the assimp path
// gives for the file, bit for bit (same floats, triangles in the same order, the same
// triangulation of quads, the same welds and normals). Returns nullopt when the file uses something this reader does not reproduce (normals on some
// corners only, an unusable normal, an index out of range, no triangles): the caller then
// uses assimp, which also words the errors.
std::optional<Mesh> LoadObjWithTinyobj(const std::string& path, const std::string& data,
                                       const LoadOptions& options);

}  // namespace fastshade::detail
