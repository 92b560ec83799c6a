#pragma once
#include "geometry/g.h"
#include "util/u.h"
