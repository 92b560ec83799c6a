// fastshade: a CPU rasterizer built around accelerated Gouraud and Phong shading.
//
//   #include <fastshade/fastshade.h>
//   fastshade::Scene scene = fastshade::SceneFromModel("bunny.obj");
//   fastshade::Image image = fastshade::Render(scene);
//   fastshade::WriteImage(image, "bunny.png");
#pragma once

#include "fastshade/error.h"
#include "fastshade/image.h"
#include "fastshade/io.h"
#include "fastshade/math.h"
#include "fastshade/mesh.h"
#include "fastshade/render.h"
#include "fastshade/scene.h"
