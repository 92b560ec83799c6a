// The direction of the automatic camera's view and what a mesh shows along it, for the
// scene of a model file (SceneFromModel), which draws both sides of a mesh that turns its
// faces away from that view.
#pragma once

#include "fastshade/math.h"
#include "fastshade/mesh.h"

namespace fastshade {

// From the target toward the eye of AutoCamera's three-quarter view (azimuth 35 degrees,
// elevation 25 degrees, above the +z side): a unit vector, the same for every scene.
Vec3 AutoViewDirection();

// Twice the projected areas of the mesh's triangles along `toEye` (an orthographic view
// from there), counter-clockwise (front-facing) and clockwise (back-facing) apart. In
// parallel blocks of triangles summed in block order: the same at any thread count.
struct FacingAreas {
  double front = 0, back = 0;
};
FacingAreas ProjectedAreas(const Mesh& mesh, Vec3 toEye);

}  // namespace fastshade
