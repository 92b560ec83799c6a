// Gouraud shading by constant increments in fixed point (METHODS.md §1, §3): the span
// shaders of methods "increments", "evenodd" and "lanes" (and the span shading of
// "sierpinski"). The arithmetic, its domain and error are in shade/gouraud_fixed.h; the
// scalar meaning of each kernel is in src/shade/reference/gouraud_reference.cc. All of
// them compute V(x) = V(xa) + (x − xa)·ΔI_h exactly (mod 2^32), so they write the same
// bytes on every target; they differ only in how the adds are chained:
//   kStreams = 1 (increments): one serial chain, one add per pixel and channel;
//   kStreams = 2 (evenodd):    two independent serial chains, even and odd pixels, each
//                              stepping by 2·ΔI_h (the paper's two hardware pipelines);
//   kStreams = 0 (lanes):      W = Lanes() chains, one per SIMD lane: lane i starts at
//                              V(xa) + i·ΔI_h and steps by W·ΔI_h, one vector add per W
//                              pixels and channel.
// The serial kinds produce their values with scalar adds into a small buffer that the
// vector loop (depth test, packing) reads; a compiler barrier keeps them serial, as the
// method is (left alone, the compiler would vectorize the induction, i.e. turn it into
// lanes). Spans run from the aligned x below x0 to a whole vector past x1, as ShadeSpan's.
#if defined(FASTSHADE_SHADE_GOURAUD_STEPS_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef FASTSHADE_SHADE_GOURAUD_STEPS_INL_H_
#undef FASTSHADE_SHADE_GOURAUD_STEPS_INL_H_
#else
#define FASTSHADE_SHADE_GOURAUD_STEPS_INL_H_
#endif

#include <algorithm>

#include "shade/gouraud_fixed.h"
#include "shade/span_common-inl.h"
#include "shade/tile_kernel-inl.h"

HWY_BEFORE_NAMESPACE();
namespace fastshade::shade::HWY_NAMESPACE {

// Scalar meaning: FixedToByte(v) = clamp(int32(v) >> F, 0, 255), lane by lane.
HWY_INLINE VU FixedToBytes(VU v) {
  const DI di;
  const DU du;
  const auto s = hn::ShiftRight<kGouraudFracBits>(hn::BitCast(di, v));
  return hn::BitCast(du, hn::Min(hn::Max(s, hn::Zero(di)), hn::Set(di, 255)));
}

// Scalar meaning: PackColor(FixedToByte(r), FixedToByte(g), FixedToByte(b)).
HWY_INLINE VU PackFixed(VU r, VU g, VU b) {
  const DU du;
  const VU ug = hn::ShiftLeft<8>(FixedToBytes(g));
  const VU ub = hn::ShiftLeft<16>(FixedToBytes(b));
  return hn::Or(hn::Or(FixedToBytes(r), ug), hn::Or(ub, hn::Set(du, 0xFF000000u)));
}

template <int kStreams>
class GouraudStepShader {
  static_assert(kStreams == 0 || kStreams == 1 || kStreams == 2, "1, 2 or W streams");

 public:
  void BeginTriangle(const raster::TriangleSetup& tri, const raster::TileRect&) { BeginTriangle(tri); }
  void BeginTriangle(const raster::TriangleSetup& tri) {
    tri_ = &tri;
    for (int k = 0; k < 3; ++k) p_[k] = MakeFixedPlane(tri.planes[k]);
    if constexpr (kStreams == 0) {
      // Lane i's offset i·ΔI_h, once per triangle (short spans would pay it per span).
      const DU du;
      for (int k = 0; k < 3; ++k) hn::Store(hn::Mul(hn::Iota(du, 0), hn::Set(du, p_[k].ax)), du, laneOffset_[k]);
    }
  }
  const FixedPlane* planes() const { return p_; }

  // The aligned x where a span starting at x0 begins its first vector.
  static int AlignedStart(int x0) { return x0 & ~(int(hn::Lanes(DF())) - 1); }

  // Shades [x0, x1) of row y with the depth test; returns the pixels written.
  uint64_t ShadeSpan(int y, int x0, int x1, uint32_t* HWY_RESTRICT colorRow,
                     float* HWY_RESTRICT depthRow) const {
    const int xa = AlignedStart(x0), dx = xa - tri_->ox, dy = y - tri_->oy;
    const uint32_t start[3] = {FixedAt(p_[0], dx, dy), FixedAt(p_[1], dx, dy), FixedAt(p_[2], dx, dy)};
    return ShadeSpanFrom(start, y, x0, x1, colorRow, depthRow);
  }

  // The same from given values at AlignedStart(x0) (sierpinski's replayed starts).
  uint64_t ShadeSpanFrom(const uint32_t start[3], int y, int x0, int x1, uint32_t* HWY_RESTRICT colorRow,
                         float* HWY_RESTRICT depthRow) const {
    if constexpr (kStreams == 0) {
      return ShadeLanes(start, y, x0, x1, colorRow, depthRow);
    } else {
      return ShadeSerial(start, y, x0, x1, colorRow, depthRow);
    }
  }

 private:
  uint64_t ShadeLanes(const uint32_t start[3], int y, int x0, int x1, uint32_t* HWY_RESTRICT colorRow,
                      float* HWY_RESTRICT depthRow) const {
    const DU du;
    const int N = int(hn::Lanes(du));
    // Lane i starts at V(xa) + i·ΔI_h and steps by W·ΔI_h.
    VU r = hn::Add(hn::Set(du, start[0]), hn::Load(du, laneOffset_[0]));
    VU g = hn::Add(hn::Set(du, start[1]), hn::Load(du, laneOffset_[1]));
    VU b = hn::Add(hn::Set(du, start[2]), hn::Load(du, laneOffset_[2]));
    const VU stepR = hn::Set(du, p_[0].ax * uint32_t(N));
    const VU stepG = hn::Set(du, p_[1].ax * uint32_t(N));
    const VU stepB = hn::Set(du, p_[2].ax * uint32_t(N));
    return ShadeSpanVectors(
        *tri_, tri_->depth.Row(y - tri_->oy), x0, x1, colorRow, depthRow, [&](VF) { return PackFixed(r, g, b); },
        [&](int) {
          r = hn::Add(r, stepR);
          g = hn::Add(g, stepG);
          b = hn::Add(b, stepB);
        });
  }

  // Keeps a value in a register from one iteration to the next, so the compiler cannot
  // rewrite the serial chain as an induction (which it would vectorize).
  static HWY_INLINE void Serial(uint32_t& v) {
#if defined(__GNUC__) || defined(__clang__)
    asm volatile("" : "+r"(v));
#endif
  }

  uint64_t ShadeSerial(const uint32_t start[3], int y, int x0, int x1, uint32_t* HWY_RESTRICT colorRow,
                       float* HWY_RESTRICT depthRow) const {
    const DI di;
    const DU du;
    const int N = int(hn::Lanes(du));
    constexpr int kChunk = 64;  // pixels per buffer fill; a tile's span is at most one
    const float zRow = tri_->depth.Row(y - tri_->oy);
    const auto lo = hn::Set(di, x0 - 1), hi = hn::Set(di, x1);
    const int xa0 = AlignedStart(x0), xEnd = xa0 + (x1 - xa0 + N - 1) / N * N;
    HWY_ALIGN uint32_t buf[3][kChunk + 16];
    const uint32_t ax0 = p_[0].ax, ax1 = p_[1].ax, ax2 = p_[2].ax;
    uint32_t v0 = start[0], v1 = start[1], v2 = start[2];  // the value of the next pixel
    uint64_t shaded = 0;
    for (int cs = xa0; cs < xEnd; cs += kChunk) {
      const int n = std::min(kChunk, xEnd - cs);
      if constexpr (kStreams == 1) {
        // I_{x+1} = I_x + ΔI_h: one add per pixel and channel, each waiting for the last.
        for (int i = 0; i < n; ++i) {
          buf[0][i] = v0, buf[1][i] = v1, buf[2][i] = v2;
          v0 += ax0, v1 += ax1, v2 += ax2;
          Serial(v0), Serial(v1), Serial(v2);
        }
      } else {
        // Even stream I_1, I_3, ... and odd stream I_2 = I_1 + ΔI_h, I_4, ..., each + 2·ΔI_h.
        // n is even except possibly in the last chunk of a 1-lane target (then one value
        // past the span is written into the buffer's slack and the chain ends there).
        uint32_t o0 = v0 + ax0, o1 = v1 + ax1, o2 = v2 + ax2;
        const uint32_t s0 = 2 * ax0, s1 = 2 * ax1, s2 = 2 * ax2;
        for (int i = 0; i < n; i += 2) {
          buf[0][i] = v0, buf[1][i] = v1, buf[2][i] = v2;
          buf[0][i + 1] = o0, buf[1][i + 1] = o1, buf[2][i + 1] = o2;
          v0 += s0, v1 += s1, v2 += s2;
          o0 += s0, o1 += s1, o2 += s2;
          Serial(v0), Serial(v1), Serial(v2);
          Serial(o0), Serial(o1), Serial(o2);
        }
      }
      for (int i = 0; i < n; i += N) {
        shaded += DepthTestAndStore(
            *tri_, zRow, cs + i, lo, hi,
            [&](VF) { return PackFixed(hn::Load(du, buf[0] + i), hn::Load(du, buf[1] + i), hn::Load(du, buf[2] + i)); },
            colorRow, depthRow);
      }
    }
    return shaded;
  }

  const raster::TriangleSetup* tri_ = nullptr;
  FixedPlane p_[3];
  HWY_ALIGN uint32_t laneOffset_[3][kStreams == 0 ? HWY_MAX_BYTES / sizeof(uint32_t) : 1];
};

// The span shader of each stepping method, which its tile kernel and the span test hook
// (ShadeGouraudSpan) run.
template <Method M>
using GouraudStepShaderOf = GouraudStepShader<M == Method::kIncrements ? 1 : M == Method::kEvenOdd ? 2 : 0>;

template <Method M>
  requires(M == Method::kIncrements || M == Method::kEvenOdd || M == Method::kLanes)
struct TileKernel<M> {
  static uint64_t Shade(const FrameShading&, const raster::TileTriangles& tris, raster::TileBuffer* fb) {
    return ShadeTileSpans(tris, fb, GouraudStepShaderOf<M>());
  }
};

}  // namespace fastshade::shade::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // FASTSHADE_SHADE_GOURAUD_STEPS_INL_H_
