// What the differential tests of the direct readers share: the same mesh bit for bit, or
// the same message, from two ways of loading a file.
#pragma once

#include <gtest/gtest.h>

#include <cstring>
#include <optional>
#include <string>

#include "fastshade/error.h"
#include "fastshade/mesh.h"

namespace fastshade::reader_tests {

inline void ExpectSameMesh(const Mesh& a, const Mesh& b, const std::string& what) {
  SCOPED_TRACE(what);
  ASSERT_EQ(a.positions.size(), b.positions.size());
  ASSERT_EQ(a.normals.size(), b.normals.size());
  ASSERT_EQ(a.indices, b.indices);
  // Bit for bit: the image must not depend on which reader ran.
  EXPECT_EQ(std::memcmp(a.positions.data(), b.positions.data(), a.positions.size() * sizeof(Vec3)), 0);
  EXPECT_EQ(std::memcmp(a.normals.data(), b.normals.data(), a.normals.size() * sizeof(Vec3)), 0);
}

// A load's mesh, or its error message.
struct Outcome {
  std::optional<Mesh> mesh;
  std::string error;
};

template <class Load>
Outcome Attempt(Load&& load) {
  Outcome out;
  try {
    out.mesh = load();
  } catch (const Error& e) {
    out.error = e.what();
  }
  return out;
}

// OBJ files that neither direct OBJ path (the parallel reader, tinyobjloader) models, so
// that each hands them on (to the serial path, to assimp): normals on some corners only
// (assimp decides per mesh), a zero normal (assimp's path computes the mesh's normals),
// a pentagon (assimp's ear clipping), a continued line, a repeated object name.
struct ObjTextCase {
  const char* name;
  const char* text;
};
inline constexpr ObjTextCase kObjCasesHandedOn[] = {
    {"some_normals.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\nf 2 4 3\n"},
    {"zero_normal.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 0\nf 1//1 2//1 3//1\n"},
    {"pentagon.obj", "v 0 0 0\nv 2 0 0\nv 3 1 0\nv 1 2 0\nv -1 1 0\nf 1 2 3 4 5\n"},
    {"continued.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 \\\n 3\n"},
    {"repeated.obj", "o a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\no b\nf 2 4 3\no a\nf 1 3 4\n"},
};

}  // namespace fastshade::reader_tests
