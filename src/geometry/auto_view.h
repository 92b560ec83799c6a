// The direction of the automatic camera's view and what a mesh shows along it, for the
// scene of a model file (SceneFromModel), which draws both sides of a mesh that turns its
// faces away from that view.
#pragma once

#include "fastshade/math.h"
#include "fastshade/mesh.h"
#include "fastshade/scene.h"

namespace fastshade {

// From the target toward the eye of the automatic camera standing at `view` (by default
// the three-quarter view: azimuth 35 degrees, elevation 25 degrees, above the +z side):
// a unit vector in world space.
Vec3 AutoViewDirection(const AutoView& view = {});

// Twice the projected areas of the mesh's triangles along `toEye` (an orthographic view
// from there), counter-clockwise (front-facing) and clockwise (back-facing) apart. In
// parallel blocks of triangles summed in block order: the same at any thread count.
struct FacingAreas {
  double front = 0, back = 0;
};
FacingAreas ProjectedAreas(const Mesh& mesh, Vec3 toEye);

// For the scene of a model file (one model, its transform the scene's up turn): both sides
// drawn and lit (no culling, two-sided) when the mesh turns its faces away from the
// automatic view, less than a quarter of its projected area facing the eye (an open mesh
// seen from behind: a single triangle, a panel, a terrain from below); back faces culled
// otherwise. A closed mesh shows as much front as back area from any direction, and the
// margin keeps rounding and small holes from changing that.
void DrawSidesForAutoView(Scene& scene);

}  // namespace fastshade
