#pragma once
#include "../render/x.h"  // the same, from this file's folder
