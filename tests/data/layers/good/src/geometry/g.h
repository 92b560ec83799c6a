#pragma once
#  include "util/u.h"  // spaces after '#' and a comment after the include
#include "fastshade/api.h"/* a block comment right after it */
#include "hwy/highway.h"
#include <CLI/CLI.hpp>
#include <util/not_ours.h>  // some library's header that shares a layer's name
/* A block comment over several lines:
#include "render/r.h"
*/
// #include "render/r.h"
inline const char* kText = R"(
#include "render/r.h"
)";
inline int kThousand = 1'000;  // a digit separator, not a character literal
