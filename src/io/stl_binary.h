#pragma once
// Internal to the library: the direct binary STL reader (src/io/stl_binary.cc) and hooks
// for the tests. The weld it uses is geometry/weld.h.

#include <cstdint>
#include <string>

#include "fastshade/io.h"
#include "fastshade/mesh.h"
#include "geometry/weld.h"

namespace fastshade::detail {

// Loads a binary STL whose size the caller has checked against its header count
// (`triangles`, non-zero and within options.max_triangles); throws Error ("PATH:
// problem"). With computed normals, the same mesh, bit for bit, as LoadModelWithAssimp
// gives for the file; with facet normals, the same corners (every corner's position and
// normal bits), each corner a vertex of its own.
Mesh LoadBinaryStl(const std::string& path, uint32_t triangles, const LoadOptions& options);

// LoadModel without the direct readers (binary STL here, plain OBJ in io/obj_reader.h):
// every format goes through assimp. For tests and measurements that compare the two.
Mesh LoadModelWithAssimp(const std::string& path, const LoadOptions& options = {});

}  // namespace fastshade::detail
