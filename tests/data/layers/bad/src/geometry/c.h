#pragma once
#include <render/x.h>
