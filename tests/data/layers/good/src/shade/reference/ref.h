#pragma once
#include "geometry/g.h"
#include "raster/r.h"
