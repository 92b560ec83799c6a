// libFuzzer target: ParseScene on arbitrary text, with a base directory holding tiny
// models (cube.obj, tetra.ply, tri.stl) that the seed scenes refer to, then a render of
// whatever parses, shrunk to at most 64x48 so one input stays fast.
//
// The oracle: ParseScene and Render either succeed or throw fastshade::Error with a one
// line message. Any other exception (say a nlohmann::json type_error escaping the
// reader), a crash or a sanitizer report is a finding.

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "fastshade/error.h"
#include "fastshade/io.h"
#include "fastshade/render.h"
#include "fuzz_common.h"

namespace {

const char kCubeObj[] =
    "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
    "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 3 4 8 7\nf 2 3 7 6\nf 1 5 8 4\n";
const char kTetraPly[] =
    "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
    "property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n"
    "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
const char kTriStl[] =
    "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
    "endloop\nendfacet\nendsolid t\n";

const std::string& BaseDir() {
  static const std::string dir = [] {
    const std::string d = fastshade::fuzz::ScratchDir();
    auto put = [&](const char* name, const char* text) {
      const std::string s = text;
      fastshade::fuzz::WriteFile(d + "/" + name, reinterpret_cast<const uint8_t*>(s.data()), s.size());
    };
    put("cube.obj", kCubeObj);
    put("tetra.ply", kTetraPly);
    put("tri.stl", kTriStl);
    return d;
  }();
  return dir;
}

void CheckMessage(const fastshade::Error& e) {
  const std::string what = e.what();
  if (what.empty() || what.find('\n') != std::string::npos) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace fastshade;
  const std::string text(reinterpret_cast<const char*>(data), size);
  LoadOptions options;
  options.max_triangles = fuzz::kFuzzMaxTriangles;
  Scene scene;
  try {
    scene = ParseScene(text, BaseDir(), "fuzz.json", options);
  } catch (const Error& e) {
    CheckMessage(e);
    return 0;
  }
  // Keep the size's validity (0 or over the maximum must still be refused by Render) but
  // make valid sizes small.
  if (scene.width >= 1 && scene.width <= kMaxImageSide) scene.width = std::min(scene.width, 64);
  if (scene.height >= 1 && scene.height <= kMaxImageSide) scene.height = std::min(scene.height, 48);
  RenderOptions render;
  render.threads = 1;
  try {
    const Image image = Render(scene, render);
    if (image.width != scene.width || image.height != scene.height ||
        image.rgb.size() != size_t(image.width) * image.height * 3)
      std::abort();
  } catch (const Error& e) {
    CheckMessage(e);
  }
  return 0;
}
