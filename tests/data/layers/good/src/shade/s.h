#pragma once
#include "raster/r.h"
#include "shade/reference/ref.h"
