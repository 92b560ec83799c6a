// The scalar reference of the accelerated Gouraud methods (METHODS.md §1–§3), one pixel at
// a time with the same integer arithmetic as the SIMD kernels (shade/gouraud_steps-inl.h,
// shade/gouraud_tile-inl.h), so both write the same bytes.
#pragma once

#include <cstdint>

#include "render/tile_loop.h"

namespace fastshade::render {

// Shades tile `tile` (already cleared) with ctx.shading->gouraudMethod, which is not
// kReference; returns the pixels shaded.
uint64_t ShadeTileGouraudReference(const TileContext& ctx, const TileRect& r, int tile, TileBuffer* fb);

}  // namespace fastshade::render
