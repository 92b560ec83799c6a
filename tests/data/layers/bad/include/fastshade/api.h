#pragma once
#include "util/u.h"  // a public header including a private one
