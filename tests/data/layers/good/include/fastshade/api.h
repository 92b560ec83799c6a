#pragma once
// Usage:
//   #include <fastshade/api.h>
#include <cstdint>

#include "fastshade/types.h"
