#include "geometry/transform.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace fastshade::geometry {

void TransformVerts(const Mesh& mesh, const Mat4& clipFromObject, const Mat4& worldFromObject,
                    const VertexLighting& lighting, VertexStream* out) {
  const size_t n = mesh.positions.size();
  // Normals transform by the inverse transpose of the upper 3x3 (non-uniform scale).
  const Mat4 normalFromObject = worldFromObject.Inverse().Transpose();
  const bool flat = lighting.model == ShadingModel::kFlat;
  const bool gouraud = lighting.model == ShadingModel::kGouraud;
  out->clip.resize(n);
  out->world.resize(flat ? n : 0);
  out->normal.resize(flat ? 0 : n);
  out->colorFront.resize(gouraud ? n : 0);
  out->colorBack.resize(gouraud && lighting.twoSided ? n : 0);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 4096), [&](const tbb::blocked_range<size_t>& range) {
    for (size_t i = range.begin(); i != range.end(); ++i) {
      const Vec3 p = mesh.positions[i];
      out->clip[i] = clipFromObject * Vec4{p.x, p.y, p.z, 1.0f};
      if (flat) {
        out->world[i] = worldFromObject.TransformPoint(p);
        continue;
      }
      const Vec3 normalWorld = Normalize(normalFromObject.TransformVector(mesh.normals[i]));
      if (!gouraud) {
        out->normal[i] = normalWorld;
        continue;
      }
      out->colorFront[i] = shade::ShadeBlinnPhong(normalWorld, *lighting.material, lighting.lights, lighting.numLights);
      if (lighting.twoSided)
        out->colorBack[i] = shade::ShadeBlinnPhong(-normalWorld, *lighting.material, lighting.lights, lighting.numLights);
    }
  });
}

}  // namespace fastshade::geometry
