// The fixed-point arithmetic the accelerated Gouraud methods of METHODS.md §1–§3 share with
// their scalar references (increments, evenodd, lanes, sierpinski; shade/methods.h).
#pragma once

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>

#include "raster/setup.h"
#include "raster/sierpinski.h"
#include "shade/methods.h"

namespace fastshade::shade {

// ---------------------------------------------------------------------------------------
// Fixed point (increments, evenodd, lanes, sierpinski).
//
// Why fixed point and not float: a float accumulator I += ΔI_h rounds at every step, so its
// error grows with the span length and, worse, depends on the order of the adds, so the
// W-lane form (lane i steps by W·ΔI_h) would give different bytes for W = 4, 8, 16 (SSE4,
// AVX2, AVX-512) and for the scalar reference. Integer adds are exact (modulo 2^32), so
// serial, two-stream, W-lane and replayed evaluation give the *same integer* for every
// pixel on every target: the methods differ only in cost, never in bytes.
//
// Format: a channel value is V = I·255·2^F with F = kGouraudFracBits = 20 fraction bits,
// held in 32 bits and stepped with wrapping (mod 2^32) adds. The three plane coefficients
// (origin value, ΔI_h, ΔI_v) are the float planes of setup (the ones `reference` uses)
// rounded to the nearest 2^-F of an 8-bit step; the origin value carries +1/2 so that the
// byte is a plain shift: byte = clamp(V >> F, 0, 255) (round half up).
//
// Domain: covered pixels lie inside the triangle, so their exact value is a convex mix of
// the vertex intensities (clamped to [0, 1] by the lighting): |V| <= 255·2^20 < 2^31 fits.
// Pixels outside (vector padding, or the origin of a sliver's plane far outside it) may
// wrap; wrapping is harmless because modular arithmetic makes the covered pixels' values
// exact anyway, and the padding is masked.
//
// Error: each coefficient is off by at most 2^-(F+1) steps, so pixel (dx, dy) from the
// plane origin is within 2^-21·(1 + |dx| + |dy|) of an 8-bit step of the exact plane of
// the float coefficients: <= 0.016 of a step at dx = dy = 16384, the largest image, and it
// does not grow with stepping (the stepped value *is* the evaluated value). Against
// `reference`, whose float evaluation adds its own rounding of row + ΔI_h·dx, bytes differ
// by at most 1 (tests/test_gouraud_methods.cc checks 10^5 triangles and a 16384-pixel span).
// Cost per pixel and channel: one 32-bit add (plus shift and clamp for the byte), where
// `reference` pays a float multiply, add, clamp, multiply by 255 and conversion.
inline constexpr int kGouraudFracBits = 20;

// Coefficients of one channel in fixed point, relative to the triangle's plane origin.
struct FixedPlane {
  uint32_t v0 = 0, ax = 0, ay = 0;
};

// round(v · 255 · 2^F) modulo 2^32; |v| is limited so the conversion is defined (values
// that large only come from degenerate slivers, whose covered pixels stay exact mod 2^32
// only below this limit: 2^62 / 2^28 = 2^34 per pixel, far beyond what setup produces).
inline uint32_t ToFixed(double v) {
  const double scaled = std::nearbyint(v * (255.0 * double(1 << kGouraudFracBits)));
  const double limit = 4.6e18;  // < 2^62
  return uint32_t(uint64_t(int64_t(std::clamp(scaled, -limit, limit))));
}

inline FixedPlane MakeFixedPlane(const raster::Plane& p) {
  return {ToFixed(p.a0) + (1u << (kGouraudFracBits - 1)), ToFixed(p.ax), ToFixed(p.ay)};
}

// Value at pixel (ox + dx, oy + dy): v0 + ax·dx + ay·dy, modulo 2^32.
inline uint32_t FixedAt(const FixedPlane& p, int dx, int dy) {
  return p.v0 + p.ax * uint32_t(dx) + p.ay * uint32_t(dy);
}

// 8-bit value: clamp(V >> F, 0, 255), V read as a signed 32-bit number.
inline uint32_t FixedToByte(uint32_t v) {
  return uint32_t(std::clamp(int32_t(v) >> kGouraudFracBits, 0, 255));
}

// Sierpinski replay in fixed point: the value at pixel (qx, qy) of `piece` (see
// raster::ForEachSierpinskiSpan) from the T0 pixel it replays. Corner pieces add the
// constant offset ΔI_h·tx + ΔI_v·ty to T0's value; the middle piece, T0 turned by 180°, is
// K3 − T0's value (it steps the other way: minus the increments), with
// K3 = V(q) + V(p) for q = (cx−1−px, cy−1−py), a constant of the triangle. The leftover
// piece (4) evaluates the plane. Modulo 2^32 every form is the same integer as FixedAt.
inline uint32_t SierpinskiValue(const FixedPlane& p, const raster::SierpinskiSplit& s, int ox, int oy,
                                int piece, int qx, int qy) {
  if (piece < 3) {
    const uint32_t offset = p.ax * uint32_t(s.tx[piece]) + p.ay * uint32_t(s.ty[piece]);
    return FixedAt(p, qx - s.tx[piece] - ox, qy - s.ty[piece] - oy) + offset;
  }
  if (piece == 3) {
    const uint32_t k3 = 2 * p.v0 + p.ax * uint32_t(s.cx - 1 - 2 * ox) + p.ay * uint32_t(s.cy - 1 - 2 * oy);
    return k3 - FixedAt(p, s.cx - 1 - qx - ox, s.cy - 1 - qy - oy);
  }
  return FixedAt(p, qx - ox, qy - oy);
}

// ---------------------------------------------------------------------------------------
// Sierpinski statistics, summed over all frames of the process (bench prints and resets
// them). A triangle is counted by the one tile that holds its first bounding-box pixel.
struct SierpinskiCounters {
  std::atomic<uint64_t> triangles{0};      // triangles shaded with method sierpinski
  std::atomic<uint64_t> fallbacks{0};      // of those, shaded by the ordinary path
  std::atomic<uint64_t> replayedPixels{0}; // pixels written by the replay of T0 (incl. T0)
  std::atomic<uint64_t> leftoverPixels{0}; // pixels of the triangle outside the split
  void Reset() {
    triangles = 0;
    fallbacks = 0;
    replayedPixels = 0;
    leftoverPixels = 0;
  }
};
SierpinskiCounters& GetSierpinskiCounters();

// Test hooks: shades the span [x0, x1) of row y of `tri` with `method` (depth test
// included) into rows indexed by absolute x, padded and aligned to whole vectors of the
// widest target (64 bytes); any length, not limited to a tile. Sierpinski, a triangle
// method, shades spans as lanes does. Returns the pixels shaded.
// The span shader is the one the method's tile kernel runs.
uint64_t ShadeGouraudSpan(Method method, const raster::TriangleSetup& tri, int y, int x0, int x1, uint32_t* color,
                          float* depth);
// ...the scalar reference of the same.
uint64_t ShadeGouraudSpanReference(Method method, const raster::TriangleSetup& tri, int y, int x0, int x1,
                                   uint32_t* color, float* depth);

}  // namespace fastshade::shade
