#pragma once
#include "fastshade/types.h"
