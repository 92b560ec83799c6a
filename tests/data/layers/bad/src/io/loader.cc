#include "geometry/ok.h"
#include "shade/s.h"  // io sits beside raster, shade and render, on geometry only
