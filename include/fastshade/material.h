#pragma once

#include "fastshade/math.h"

namespace fastshade {

// Blinn-Phong coefficients (docs/scene-format.md, "Lighting"): ambient multiplies the
// scene's ambient light, diffuse and specular each light's colour.
struct Material {
  Vec3 ambient{0.8f, 0.6f, 0.5f};
  Vec3 diffuse{0.8f, 0.6f, 0.5f};
  Vec3 specular{0.5f, 0.5f, 0.5f};
  float shininess = 64;
};

}  // namespace fastshade
