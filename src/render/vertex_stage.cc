#include "render/vertex_stage.h"

#include "util/parallel.h"
#include "util/fresh_memory.h"

namespace fastshade::render {

void TransformVerts(const Mesh& mesh, const VertexTransform& transform, VertexStream* out) {
  const size_t n = mesh.positions.size();
  const VertexLighting& lighting = transform.lighting;
  const bool flat = lighting.model == ShadingModel::kFlat;
  const bool gouraud = lighting.model == ShadingModel::kGouraud;
  // Kept from frame to frame; the first frame's fresh arrays are faulted in by all threads.
  auto fit = [](auto& v, size_t size) {
    if (v.size() != size) detail::ResizeFresh(v, size);
  };
  fit(out->clip, n);
  fit(out->world, flat ? n : 0);
  fit(out->normal, flat ? 0 : n);
  fit(out->colorFront, gouraud ? n : 0);
  fit(out->colorBack, gouraud && lighting.twoSided ? n : 0);
  fit(out->fullModel, gouraud && lighting.specularCutoff ? n : 0);
  parallel::ForRanges(0, n, 4096, [&](size_t lo, size_t hi) {
    for (size_t i = lo; i != hi; ++i) {
      const TransformedVertex v = TransformVertex(transform, mesh.positions[i], flat ? Vec3() : mesh.normals[i],
                                                  mesh.colors.empty() ? nullptr : &mesh.colors[i]);
      out->clip[i] = v.clip;
      if (flat) {
        out->world[i] = v.world;
        continue;
      }
      out->normal[i] = v.normal;
      if (!gouraud) continue;
      out->colorFront[i] = v.colorFront;
      if (lighting.twoSided) out->colorBack[i] = v.colorBack;
      if (lighting.specularCutoff) out->fullModel[i] = v.fullModel;
    }
  });
}

}  // namespace fastshade::render
