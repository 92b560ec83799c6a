#pragma once
#include "./../geometry/g.h"
