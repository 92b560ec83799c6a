#pragma once
#include "fastshade/api.h"
#include "geometry/g.h"
#include "raster/r.h"
#include "shade/s.h"
#include "util/u.h"
