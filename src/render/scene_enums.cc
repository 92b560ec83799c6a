#include "fastshade/scene.h"

namespace fastshade {

const char* ToString(ShadingModel model) {
  switch (model) {
    case ShadingModel::kFlat: return "flat";
    case ShadingModel::kGouraud: return "gouraud";
    case ShadingModel::kPhong: return "phong";
  }
  return "?";
}

std::optional<ShadingModel> ParseShadingModel(const std::string& name) {
  if (name == "flat") return ShadingModel::kFlat;
  if (name == "gouraud") return ShadingModel::kGouraud;
  if (name == "phong") return ShadingModel::kPhong;
  return std::nullopt;
}

std::vector<std::string> SupportedMethods(ShadingModel model) {
  switch (model) {
    case ShadingModel::kFlat: return {"face"};
    // METHODS.md §1-§4; src/shade/gouraud_method.h. The first is the default.
    case ShadingModel::kGouraud: return {"reference", "increments", "evenodd", "lanes", "sierpinski", "highlight"};
    // METHODS.md §6-§8; src/shade/phong_method.h. The first is the default.
    case ShadingModel::kPhong: return {"exact", "fast-rsqrt", "adaptive-normalize", "slerp", "hybrid"};
  }
  return {};
}

}  // namespace fastshade
