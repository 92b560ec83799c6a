#include <string>

#include "fastshade/api.h"
#include "geometry/g.h"
#include "io/reader.h"
#include "util/u.h"
