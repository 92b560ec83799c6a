#pragma once
// Internal to the loaders: the two ways they look at an assimp vector, shared by the
// assimp path (io/assimp_reader.cc) and the direct readers (io/stl_reader.cc,
// io/obj_reader.cc) so that they refuse the same vertices with the same words.

#include <assimp/types.h>

#include <cmath>
#include <cstdio>
#include <string>

namespace fastshade::detail {

inline bool Finite(const aiVector3D& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// "(x, y, z)" with %g, as the error messages print a vertex.
inline std::string Format3(const aiVector3D& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%g, %g, %g)", v.x, v.y, v.z);
  return buf;
}

}  // namespace fastshade::detail
