#pragma once
#include "geometry/ok.h"
