// Shared pieces of the fastshade command line: scene loading with overrides.
#pragma once

#include <optional>
#include <string>

#include "fastshade/fastshade.h"

namespace fastshade::cli {

// Settings common to `render` and `bench` that override the scene.
struct SceneOverrides {
  std::string input;  // SCENE.json, a model file, or empty for the built-in scene
  std::string size;   // "WxH"
  std::string shading;
  std::string method;
  std::optional<float> shininess;
  std::string background;  // "R,G,B"
  std::string cull;
  bool twoSided = false;
  bool perspectiveCorrect = false;
  float creaseAngle = 180.0f;
};

// A command-line usage error (exit status 2), as opposed to a failure (status 1).
struct UsageError : Error {
  using Error::Error;
};

Scene LoadSceneWithOverrides(const SceneOverrides& o);

int RunBench(const SceneOverrides& overrides, int threads, int frames, int warmup, bool json,
             bool scalarReference);

}  // namespace fastshade::cli
