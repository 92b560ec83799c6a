// Sample patterns for anti-aliasing by supersampling (Scene::samples): where in a pixel
// each of a frame's samples lies. The renderer draws the frame once per sample, with the
// geometry shifted so that the pixel centres fall on the sample's position, and averages
// the results (render/renderer.cc): every sample is rasterized and shaded like a pixel of
// a one-sample frame, so watertightness, the top-left rule and determinism hold per
// sample.
#pragma once

#include <span>

#include "raster/edge.h"

namespace fastshade::raster {

// An offset from the pixel centre in sixteenths of a pixel, x right and y down.
struct SampleOffset {
  int x, y;
};

// The standard Direct3D 11 multisample patterns (D3D11_STANDARD_MULTISAMPLE_PATTERN), which
// GPUs use and whose quality is known: 4 samples on a rotated grid (every row and column
// of the 4x4 sub-grid holds one sample, so near-horizontal and near-vertical edges get 5
// levels rather than an ordered grid's 3), 8 and 16 spread the same way. Sixteenths of a
// pixel are exact on the snapping grid (kSubpixel = 256 steps a pixel).
inline constexpr SampleOffset kSamples1[] = {{0, 0}};
inline constexpr SampleOffset kSamples2[] = {{4, 4}, {-4, -4}};
inline constexpr SampleOffset kSamples4[] = {{-2, -6}, {6, -2}, {-6, 2}, {2, 6}};
inline constexpr SampleOffset kSamples8[] = {{1, -3}, {-1, 3}, {5, 1}, {-3, -5}, {-5, 5}, {-7, -1}, {3, 7}, {7, -7}};
inline constexpr SampleOffset kSamples16[] = {{1, 1},  {-1, -3}, {-3, 2}, {4, -1}, {-5, -2}, {2, 5},
                                              {5, 3},  {3, -5},  {-2, 6}, {0, -7}, {-4, -6}, {-6, 4},
                                              {-8, 0}, {7, -4},  {6, 7},  {-7, -8}};
static_assert(kSubpixel % 16 == 0, "sample offsets must be exact on the snapping grid");

// The pattern of `count` samples (1, 2, 4, 8 or 16; anything else gives an empty span).
inline std::span<const SampleOffset> SamplePattern(int count) {
  switch (count) {
    case 1:
      return kSamples1;
    case 2:
      return kSamples2;
    case 4:
      return kSamples4;
    case 8:
      return kSamples8;
    case 16:
      return kSamples16;
    default:
      return {};
  }
}

}  // namespace fastshade::raster
