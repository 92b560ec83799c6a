#include "shade/adaptive.h"

#include <algorithm>

#include "shade/highlight.h"

namespace fastshade::shade {

uint64_t MarkAdaptive(const FrameShading& shading, const AdaptiveTriangle& t, uint16_t material, bool twoSided,
                      raster::SetupList* tris, size_t first, AdaptiveCount count) {
  int known[2] = {-1, -1};  // phong: the decision for the front and the back side, once made
  uint64_t full = 0;
  for (size_t i = first; i < tris->size(); ++i) {
    raster::TriangleSetup& tri = (*tris)[i];
    const int side = (tri.flags & raster::kBackFacing) && twoSided ? 1 : 0;
    bool keeps = true;
    switch (shading.Model()) {
      case ShadingModel::kFlat:
        keeps = t.faceFull[side];
        break;
      case ShadingModel::kGouraud:
        keeps = ((t.vertexFull[0] | t.vertexFull[1] | t.vertexFull[2]) >> side) & 1;
        break;
      case ShadingModel::kPhong:
        if (known[side] < 0)
          known[side] = TriangleMayHaveHighlight(t.normal, side ? -1.0f : 1.0f, shading.lights.data(),
                                                 int(shading.lights.size()), shading.CutoffsOf(material));
        keeps = known[side] != 0;
        break;
    }
    if (keeps)
      full += 1;
    else
      tri.flags |= raster::kNoHighlight;
  }
  return count == AdaptiveCount::kInputTriangle ? std::min<uint64_t>(full, 1) : full;
}

}  // namespace fastshade::shade
