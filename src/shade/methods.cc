#include "shade/methods.h"

#include <string>
#include <vector>

namespace fastshade::shade {

std::span<const MethodInfo> MethodsOf(ShadingModel model) {
  int first = 0;
  while (first < kNumMethods && kMethods[first].model != model) ++first;
  int end = first;
  while (end < kNumMethods && kMethods[end].model == model) ++end;
  return {kMethods + first, kMethods + end};
}

Method DefaultMethod(ShadingModel model) { return MethodsOf(model).front().id; }

std::optional<Method> FindMethod(ShadingModel model, std::string_view name) {
  for (const MethodInfo& m : MethodsOf(model))
    if (m.name == name) return m.id;
  return std::nullopt;
}

Method ResolveMethod(Method requested, bool perspectiveCorrect, int numLights) {
  Method m = requested;
  if (perspectiveCorrect) m = Info(m).perspectiveFallback;
  if (Info(m).maxLights > 0 && numLights > Info(m).maxLights) m = Info(m).manyLightsFallback;
  return m;
}

}  // namespace fastshade::shade

namespace fastshade {

const char* ToString(ShadingModel model) {
  for (const shade::ShadingModelInfo& m : shade::kShadingModels)
    if (m.model == model) return m.name.data();
  return "?";
}

std::optional<ShadingModel> ParseShadingModel(const std::string& name) {
  for (const shade::ShadingModelInfo& m : shade::kShadingModels)
    if (m.name == name) return m.model;
  return std::nullopt;
}

std::vector<std::string> SupportedMethods(ShadingModel model) {
  std::vector<std::string> names;
  for (const shade::MethodInfo& m : shade::MethodsOf(model)) names.emplace_back(m.name);
  return names;
}

}  // namespace fastshade
