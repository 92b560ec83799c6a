// libFuzzer target: LoadModel on one model format family, fed through a file so that
// our prechecks (header counts, truncation, text-ness) run exactly as for a user's file.
// Built once per family with FASTSHADE_FUZZ_EXT = ".obj", ".ply", ".stl" or ".gltf"
// (the glTF target writes .glb when the input starts with the GLB magic "glTF").
//
// The OBJ target also fuzzes the material library: what follows a line "#mtl" of the
// input is written beside the model as model.mtl (and the line and the rest cut from the
// OBJ), so that an input with "mtllib model.mtl" has assimp read both files.
//
// The oracle: LoadModel either returns a mesh that passes ValidateMesh (finite positions
// and normals, indices in range, within the triangle budget) or throws fastshade::Error
// with a one-line message. Anything else (a crash, a sanitizer report, another exception
// type, a multi-line message) is a finding.

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#include "fastshade/error.h"
#include "fastshade/io.h"
#include "fastshade/mesh.h"
#include "fuzz_common.h"

#ifndef FASTSHADE_FUZZ_EXT
#error "define FASTSHADE_FUZZ_EXT"
#endif

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace fastshade;
  std::string ext = FASTSHADE_FUZZ_EXT;
  if (ext == ".gltf" && size >= 4 && std::memcmp(data, "glTF", 4) == 0) ext = ".glb";
  const std::string path = fuzz::ScratchDir() + "/model" + ext;
  if (ext == ".obj") {
    const std::string text(reinterpret_cast<const char*>(data), size);
    const size_t mark = text.find("\n#mtl\n");
    const std::string mtl = mark == std::string::npos ? std::string() : text.substr(mark + 6);
    fuzz::WriteFile(fuzz::ScratchDir() + "/model.mtl", reinterpret_cast<const uint8_t*>(mtl.data()), mtl.size());
    if (mark != std::string::npos) size = mark + 1;
  }
  fuzz::WriteFile(path, data, size);
  LoadOptions options;
  options.max_triangles = fuzz::kFuzzMaxTriangles;
  // Exercise the crease-angle path too, chosen by the last byte.
  if (size > 0 && (data[size - 1] & 1)) options.crease_angle_deg = 30.0f;
  Mesh mesh;
  try {
    mesh = LoadModel(path, options);
  } catch (const Error& e) {
    // A refusal is fine, but it must be one line naming the file.
    const std::string what = e.what();
    if (what.rfind(path + ": ", 0) != 0 || what.find('\n') != std::string::npos) std::abort();
    return 0;
  }
  // A loaded mesh must satisfy the invariants the renderer relies on; ValidateMesh throws
  // (uncaught here: a finding) when one is violated.
  ValidateMesh(mesh, path);
  if (mesh.TriangleCount() == 0 || mesh.TriangleCount() > options.max_triangles) std::abort();
  return 0;
}
