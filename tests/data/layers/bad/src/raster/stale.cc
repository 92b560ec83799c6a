#include "raster/gone.h"
