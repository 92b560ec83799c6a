#include "geometry/transform.h"

#include "parallel/parallel.h"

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
  out->fullModel.resize(gouraud && lighting.specularCutoff ? n : 0);
  parallel::ForRanges(0, n, 4096, [&](size_t lo, size_t hi) {
    for (size_t i = lo; i != hi; ++i) {
      const Vec3 p = mesh.positions[i];
      out->clip[i] = clipFromObject * Vec4{p.x, p.y, p.z, 1.0f};
      if (flat) {
        out->world[i] = worldFromObject.TransformPoint(p);
        continue;
      }
      const Vec3 normalWorld = Normalize(normalFromObject.TransformVector(mesh.normals[i]));
      // Gouraud keeps the normal too: the highlight method splits triangles by it.
      out->normal[i] = normalWorld;
      if (!gouraud) continue;
      // Adaptive shading: a vertex leaves out each light's specular term below its cutoff
      // (half a level in all), which moves every interpolated pixel by less than that.
      const float* cut = lighting.specularCutoff;
      out->colorFront[i] = shade::ShadeBlinnPhong(normalWorld, *lighting.material, lighting.lights, lighting.numLights, cut);
      if (lighting.twoSided)
        out->colorBack[i] = shade::ShadeBlinnPhong(-normalWorld, *lighting.material, lighting.lights, lighting.numLights, cut);
      if (cut)
        out->fullModel[i] = uint8_t(shade::SpecularKept(normalWorld, lighting.lights, lighting.numLights, cut) |
                                    (lighting.twoSided && shade::SpecularKept(-normalWorld, lighting.lights,
                                                                              lighting.numLights, cut)) << 1);
    }
  });
}

}  // namespace fastshade::geometry
