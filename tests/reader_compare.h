// What the differential tests of the direct readers share: the same mesh bit for bit, or
// the same message, from two ways of loading a file.
#pragma once

#include <gtest/gtest.h>

#include <cstring>
#include <optional>
#include <string>

#include "fastshade/error.h"
#include "fastshade/mesh.h"

namespace fastshade::testing {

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

}  // namespace fastshade::testing
