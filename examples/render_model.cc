// The smallest complete use of the library: load a model (or build the teapot scene),
// render it with exact Phong shading and write a PNG.
//   render_model [MODEL] [OUT.png]   (examples/consumer builds it against an installed fastshade)
#include <cstdio>

#include <fastshade/fastshade.h>

int main(int argc, char** argv) {
  try {
    fastshade::Scene scene = argc > 1 ? fastshade::SceneFromModel(argv[1]) : fastshade::BuiltinScene();
    scene.width = 800;
    scene.height = 600;
    scene.shading.model = fastshade::ShadingModel::kPhong;

    fastshade::RenderStats stats;
    const fastshade::Image image = fastshade::Render(scene, {}, &stats);
    const char* out = argc > 2 ? argv[2] : "example.png";
    fastshade::WriteImage(image, out);
    std::printf("%s: %llu triangles, %.2f ms\n", out, static_cast<unsigned long long>(stats.triangles_in),
                stats.ms_total);
    return 0;
  } catch (const fastshade::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
