// The accelerated Phong methods of METHODS.md §6–§8 on whole vectors: a span is cut into
// blocks by ForEachPhongBlock (phong_blocks.h, shared with the scalar reference), and each
// block that passed its error bound is shaded from its two exact ends:
//   adaptive-normalize (§7): N = lerp of the unit end normals, not normalized per pixel;
//   slerp (§8):              N·L and N·H by the cosine recurrence along the great arc;
//   hybrid (§6):             the intensity itself linear between the ends' full models.
// Blocks that failed are shaded by the exact per-pixel shader (phong-inl.h). Affine
// interpolation only: with perspective_correct the registry runs `exact` instead.
#if defined(FASTSHADE_SHADE_PHONG_METHODS_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef FASTSHADE_SHADE_PHONG_METHODS_INL_H_
#undef FASTSHADE_SHADE_PHONG_METHODS_INL_H_
#else
#define FASTSHADE_SHADE_PHONG_METHODS_INL_H_
#endif

#include <cmath>

#include "shade/phong-inl.h"
#include "shade/phong_blocks.h"
#include "shade/phong_cells.h"
#include "shade/span_common-inl.h"
#include "shade/specular-inl.h"
#include "shade/tile_kernel-inl.h"

HWY_BEFORE_NAMESPACE();
namespace fastshade::shade::HWY_NAMESPACE {

// Scalar meaning: Lerp(t, a, d) = a + t·d, lane by lane.
HWY_INLINE VF Lerp(VF t, float a, float d) {
  const DF df;
  return hn::Add(hn::Set(df, a), hn::Mul(t, hn::Set(df, d)));
}
// Scalar meaning: PackColor(i0 + t·d), each channel clamped to [0, 1] and rounded.
HWY_INLINE VU LerpColor(VF t, Vec3 i0, Vec3 d) {
  return PackColor(Lerp(t, i0.x, d.x), Lerp(t, i0.y, d.y), Lerp(t, i0.z, d.z));
}

// Slerp of block [a, b] with N·L and N·H of every light by the recurrence (§8)
//   x(t + W) = 2cos(Wφ)·x(t) − x(t − W),
// lane i of a vector holding pixel t = xa + i − a.x, so one step moves every lane W pixels.
// Seeded from the closed form x(t) = P·cos(tφ) + Q·sin(tφ) at the block's first vector and
// again every `reseed` steps, which bounds the rounding drift (PhongMaterialBounds).
class SlerpRecurrence {
 public:
  SlerpRecurrence(const PhongEnd& a, const PhongEnd& b, const FrameLight* lights, int numLights, int reseed)
      : basis_(MakeSlerpBasis(a.n, b.n, b.x - a.x)), ax_(a.x), numDots_(2 * numLights), reseed_(reseed) {
    const DF df;
    const int N = int(hn::Lanes(df));
    for (int i = 0; i < numLights; ++i) {
      p_[2 * i] = Dot(basis_.a, lights[i].L), q_[2 * i] = Dot(basis_.tangent, lights[i].L);
      p_[2 * i + 1] = Dot(basis_.a, lights[i].H), q_[2 * i + 1] = Dot(basis_.tangent, lights[i].H);
    }
    const double stepAngle = double(N) * double(basis_.phi);
    cosStep_ = float(std::cos(stepAngle));
    sinStep_ = float(std::sin(stepAngle));
    twoCos_ = 2.0f * cosStep_;
  }

  // Closed-form values at the vector starting at xa and the one before it.
  void Seed(int xa) {
    const DF df;
    const DI di;
    const VF t = hn::ConvertTo(df, hn::Add(hn::Set(di, xa - ax_), hn::Iota(di, 0)));
    const VF angle = hn::Mul(t, hn::Set(df, basis_.phi));
    const VF c = hn::Cos(df, angle), s = hn::Sin(df, angle);
    // Scalar meaning: cos(a − Wφ) = cos a·cos Wφ + sin a·sin Wφ; sin(a − Wφ) likewise.
    const VF cw = hn::Set(df, cosStep_), sw = hn::Set(df, sinStep_);
    const VF cPrev = hn::Add(hn::Mul(c, cw), hn::Mul(s, sw));
    const VF sPrev = hn::Sub(hn::Mul(s, cw), hn::Mul(c, sw));
    for (int k = 0; k < numDots_; ++k) {
      const VF p = hn::Set(df, p_[k]), q = hn::Set(df, q_[k]);
      cur_[k] = hn::Add(hn::Mul(p, c), hn::Mul(q, s));
      prev_[k] = hn::Add(hn::Mul(p, cPrev), hn::Mul(q, sPrev));
    }
    steps_ = 0;
  }
  // From the vector at xa to the next one: two multiplications and two subtractions per
  // light (N·L and N·H) for W pixels.
  void Advance(int xa) {
    const DF df;
    if (++steps_ >= reseed_) return Seed(xa + int(hn::Lanes(df)));
    const VF twoC = hn::Set(df, twoCos_);
    for (int k = 0; k < numDots_; ++k) {
      const VF next = hn::Sub(hn::Mul(twoC, cur_[k]), prev_[k]);
      prev_[k] = cur_[k];
      cur_[k] = next;
    }
  }
  VF NdotL(int light) const { return cur_[2 * light]; }
  VF NdotH(int light) const { return cur_[2 * light + 1]; }

 private:
  SlerpBasis basis_;
  int ax_, numDots_, reseed_;
  int steps_ = 0;
  float cosStep_ = 1, sinStep_ = 0, twoCos_ = 2;
  float p_[2 * kPhongMaxLights], q_[2 * kPhongMaxLights];
  VF cur_[2 * kPhongMaxLights], prev_[2 * kPhongMaxLights];
};

template <Method kMethod, SpecularKind kSpecular>
class PhongMethodShader {
  using ExactShader = PhongShader<false, kSpecular, true>;

 public:
  explicit PhongMethodShader(const FrameShading& s)
      : shading_(s), exact_(s.materials.data(), s.lights.data(), int(s.lights.size()), s.sceneAmbient) {}

  // The triangle in tile r: its bound decided once for all its spans there.
  void BeginTriangle(const raster::TriangleSetup& tri, const raster::TileRect& r) {
    tri_ = &tri;
    exact_.BeginTriangle(tri);
    cells_.Begin(shading_, tri, r);
    trivial_ = cells_.Trivial();
  }

  ~PhongMethodShader() { GetPhongCounters().Add(cheapPixels_, exactPixels_, ends_); }

  uint64_t ShadeSpan(int y, int x0, int x1, uint32_t* colorRow, float* depthRow) {
    const int dy = y - tri_->oy;
    const Span span{exact_.BeginRow(*tri_, dy), tri_->depth.Row(dy), colorRow, depthRow};
    if (trivial_) {  // the exact shader, as the block path would choose for every pixel
      exactPixels_ += uint64_t(x1 - x0);
      return Fill(span, x0, x1, [&](VF dx) { return exact_.Shade(span.row, dx); });
    }
    PhongSpanContext c = cells_.context();
    if constexpr (kMethod == Method::kSlerp) {
      // Slerp runs along whole spans: with every cell it crosses passing, one block.
      bool all = true;
      cells_.ForEachPiece(y, x0, x1, [&](int, int, const PhongTileCells::Cell* cell) { all = all && cell; });
      c.patchPasses = all;
      return ShadeBlocks(c, span, x0, x1);
    } else {
      return ShadePieces(c, span, y, x0, x1);
    }
  }

 private:
  // The row of the span being shaded: the exact shader's row values and where it writes.
  struct Span {
    typename ExactShader::Row row;
    float zRow;
    uint32_t* colorRow;
    float* depthRow;
  };

  // Pixels [px0, px1) of the span with color(dx), depth-tested.
  template <class ColorFn>
  uint64_t Fill(const Span& span, int px0, int px1, ColorFn&& color) const {
    return ShadeSpanVectors(*tri_, span.zRow, px0, px1, span.colorRow, span.depthRow, color, [](int) {});
  }

  // Adaptive-normalize and hybrid: the span in pieces of passing cells (the cheap form over
  // the whole cell) and runs of failing ones (blocks).
  uint64_t ShadePieces(const PhongSpanContext& c, const Span& span, int y, int x0, int x1) {
    const raster::Plane* p = tri_->planes;
    uint64_t shaded = 0;
    cells_.ForEachPiece(y, x0, x1, [&](int px0, int px1, const PhongTileCells::Cell* cell) {
      if (!cell) {
        shaded += ShadeBlocks(c, span, px0, px1);
        return;
      }
      cheapPixels_ += uint64_t(px1 - px0);
      if constexpr (kMethod == Method::kAdaptiveNormalize) {
        // The cell within the bound: the linear normal, unnormalized.
        shaded += Fill(span, px0, px1, [&](VF dx) {
          return ShadeUnitNormal<kSpecular>(*c.material, c.lights, c.numLights, c.specular,
                                            EvalPlane(span.row.a[0], p[0].ax, dx), EvalPlane(span.row.a[1], p[1].ax, dx),
                                            EvalPlane(span.row.a[2], p[2].ax, dx));
        });
      } else {
        // The cell within the bound: its corners' intensity, bilinearly.
        Vec3 left, right;
        float inv;
        PhongTileCells::HybridRow(*cell, y, &left, &right, &inv);
        const Vec3 d = (right - left) * inv;
        const VF toT = hn::Set(DF(), float(tri_->ox - cell->x0));
        shaded += Fill(span, px0, px1, [&](VF dx) { return LerpColor(hn::Add(dx, toT), left, d); });
      }
    });
    return shaded;
  }

  // Span [x0, x1) cut into blocks (ForEachPhongBlock), each shaded from its ends or exactly.
  uint64_t ShadeBlocks(const PhongSpanContext& c, const Span& span, int x0, int x1) {
    const DF df;
    const raster::Plane* p = tri_->planes;
    const FrameMaterial& m = *c.material;
    uint64_t shaded = 0;
    // The interpolated normal at x, the same floats as the per-pixel shader's EvalPlane.
    auto normalAt = [&](int x) {
      ++ends_;
      const int dx = x - tri_->ox;
      return Vec3{p[0].At(span.row.a[0], dx), p[1].At(span.row.a[1], dx), p[2].At(span.row.a[2], dx)};
    };
    ForEachPhongBlock(c, x0, x1, normalAt, [&](int px0, int px1, const PhongEnd* a, const PhongEnd* b) {
      (a ? cheapPixels_ : exactPixels_) += uint64_t(px1 - px0);
      if (!a) {
        shaded += Fill(span, px0, px1, [&](VF dx) { return exact_.Shade(span.row, dx); });
        return;
      }
      // t = x − a.x for the lanes; 1/(b.x − a.x) spreads the end difference per pixel.
      const VF toT = hn::Set(df, float(tri_->ox - a->x));
      const float inv = b->x > a->x ? 1.0f / float(b->x - a->x) : 0.0f;
      if constexpr (kMethod == Method::kAdaptiveNormalize) {
        // Scalar meaning: N(x) = a.n + (x − a.x)·(b.n − a.n)/(b.x − a.x), used unnormalized.
        const Vec3 d = (b->n - a->n) * inv;
        shaded += Fill(span, px0, px1, [&](VF dx) {
          const VF t = hn::Add(dx, toT);
          return ShadeUnitNormal<kSpecular>(m, c.lights, c.numLights, c.specular, Lerp(t, a->n.x, d.x),
                                            Lerp(t, a->n.y, d.y), Lerp(t, a->n.z, d.z));
        });
      } else if constexpr (kMethod == Method::kHybrid) {
        // Scalar meaning: I(x) = a.I + (x − a.x)·(b.I − a.I)/(b.x − a.x), clamped per pixel.
        const Vec3 d = (b->intensity - a->intensity) * inv;
        const Vec3 i0 = a->intensity;
        shaded += Fill(span, px0, px1, [&](VF dx) { return LerpColor(hn::Add(dx, toT), i0, d); });
      } else {
        static_assert(kMethod == Method::kSlerp);
        SlerpRecurrence rec(*a, *b, c.lights, c.numLights, c.bounds->slerpReseedSteps);
        rec.Seed(px0 & ~(int(hn::Lanes(df)) - 1));
        shaded += ShadeSpanVectors(
            *tri_, span.zRow, px0, px1, span.colorRow, span.depthRow,
            [&](VF) {
              return ShadeFromDots<kSpecular>(m, c.lights, c.numLights, c.specular, [&](int i, VF* ndl, VF* ndh) {
                *ndl = rec.NdotL(i);
                *ndh = rec.NdotH(i);
              });
            },
            [&](int xa) { rec.Advance(xa); });
      }
    });
    return shaded;
  }

  const FrameShading& shading_;
  // Blocks that fail their bound: the full model per pixel, normalized by the reciprocal
  // square root and one Newton step (relative error <= 2e-7 on x86 SIMD targets).
  ExactShader exact_;
  PhongTileCells cells_;
  bool trivial_ = false;
  const raster::TriangleSetup* tri_ = nullptr;
  uint64_t cheapPixels_ = 0, exactPixels_ = 0, ends_ = 0;
};

// The blocked methods' tile kernels: the specular evaluator a template parameter, one
// switch per tile.
template <Method M>
  requires(M == Method::kAdaptiveNormalize || M == Method::kSlerp || M == Method::kHybrid)
struct TileKernel<M> {
  static uint64_t Shade(const FrameShading& s, const raster::TileTriangles& tris, raster::TileBuffer* fb) {
    return WithSpecularKind(s.specular, [&](auto spec) -> uint64_t {
      return ShadeTileSpans(tris, fb, PhongMethodShader<M, decltype(spec)::value>(s));
    });
  }
};

}  // namespace fastshade::shade::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // FASTSHADE_SHADE_PHONG_METHODS_INL_H_
