#pragma once
// A backward include: geometry is below render.
#include "render/x.h"
