#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/r.cc"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"

#include "render/r.h"
#include "shade/reference/ref.h"
