// fastshade methods: the registry of shading methods (src/shade/methods.h) as a table,
// the one docs/scene-format.md shows (a test holds the two equal).
#include "shade/methods.h"

#include <cstdio>
#include <string>

#include "cli.h"

namespace fastshade::cli {
namespace {

std::string BoundText(const shade::MethodInfo& m) {
  switch (m.bound.kind) {
    case shade::ErrorBoundKind::kReference:
      return "the reference";
    case shade::ErrorBoundKind::kLevels:
      return "<= " + std::to_string(m.bound.levels) + " level";
    case shade::ErrorBoundKind::kTolerance:
      return "<= ceil(255 x tolerance) levels";
    case shade::ErrorBoundKind::kNone:
      return "none (on purpose)";
  }
  return "?";
}

// The bound and, where it is not the reference itself, why it holds.
std::string BoundWithNote(const shade::MethodInfo& m) {
  if (m.bound.kind == shade::ErrorBoundKind::kReference) return BoundText(m);
  return BoundText(m) + ": " + std::string(m.note);
}

// "§N " or three spaces: the column of the plain table (§ is two bytes of UTF-8).
std::string SectionColumn(const shade::MethodInfo& m) {
  return m.section.empty() ? "   " : std::string(m.section) + " ";
}

std::string FallbackText(const shade::MethodInfo& m, shade::Method fallback) {
  return fallback == m.id ? std::string("itself") : std::string(shade::Info(fallback).name);
}

}  // namespace

int RunMethods(bool markdown) {
  if (markdown) {
    std::printf(
        "| shading | method | METHODS.md | what it does | error against the model's reference | "
        "with perspective | with more lights |\n|---|---|---|---|---|---|---|\n");
  }
  for (const shade::MethodInfo& m : shade::kMethods) {
    const std::string manyLights =
        m.maxLights > 0 ? "> " + std::to_string(m.maxLights) + ": " + FallbackText(m, m.manyLightsFallback) : "any";
    if (markdown) {
      std::printf("| %s | `%s` | %s | %s | %s | %s | %s |\n", ToString(m.model), std::string(m.name).c_str(),
                  std::string(m.section).c_str(), std::string(m.summary).c_str(), BoundWithNote(m).c_str(),
                  FallbackText(m, m.perspectiveFallback).c_str(), manyLights.c_str());
    } else {
      std::printf("%-8s %-19s %s %s\n", ToString(m.model), std::string(m.name).c_str(), SectionColumn(m).c_str(),
                  std::string(m.summary).c_str());
    }
  }
  return 0;
}

}  // namespace fastshade::cli
