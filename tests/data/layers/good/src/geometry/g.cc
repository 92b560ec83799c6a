#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "geometry/g.cc"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"
// A #define naming a higher layer's file is not an include:
#define FIXTURE_NOT_AN_INCLUDE "render/r.h"

#include "geometry/g.h"

#if HWY_ONCE
#include "geometry/local.h"
#include "local.h"  // next to this file: geometry/local.h
#endif  // HWY_ONCE
