// The specular evaluators of specular.h on whole vectors. The kind is a template
// parameter (resolved once per frame, WithSpecularKind); the constants are per material.
// Every operation is the scalar form's, in the same order, so the results are the same
// floats except where Highway's Acos/Cos/Exp/Log differ from std:: by a few ulp.
#if defined(FASTSHADE_SHADE_SPECULAR_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef FASTSHADE_SHADE_SPECULAR_INL_H_
#undef FASTSHADE_SHADE_SPECULAR_INL_H_
#else
#define FASTSHADE_SHADE_SPECULAR_INL_H_
#endif

#include <type_traits>

#include "hwy/contrib/math/math-inl.h"
#include "shade/span_common-inl.h"
#include "shade/specular.h"

HWY_BEFORE_NAMESPACE();
namespace fastshade::shade::HWY_NAMESPACE {

// x^n for x in [0, 1] as exp(n * log(x)), 0 where x is 0, 1 for n = 0 (as std::pow).
// Highway's Log and Exp are within a few ulp, so for results >= 2^-9 the relative error
// stays below 1e-5 for n up to 10000: far under half an 8-bit step.
HWY_INLINE VF PowUnit(VF x, float n) {
  const DF df;
  if (n == 0.0f) return hn::Set(df, 1.0f);
  const auto positive = hn::Gt(x, hn::Zero(df));
  const VF safeX = hn::IfThenElse(positive, x, hn::Set(df, 1.0f));
  const VF p = hn::Exp(df, hn::Mul(hn::Set(df, n), hn::Log(df, safeX)));
  return hn::IfThenElseZero(positive, p);
}

// Scalar meaning: RaiseSpecular(u, e): (u*u)*u if e.cube, then e.squarings squarings.
HWY_INLINE VF RaiseSpecularV(VF u, const SpecularEval& e) {
  if (e.cube) u = hn::Mul(hn::Mul(u, u), u);
  for (int s = 0; s < e.squarings; ++s) u = hn::Mul(u, u);
  return u;
}

// Scalar meaning: EvalSpecular(e, t) of specular.h for the kind kKind.
template <SpecularKind kKind>
HWY_INLINE VF EvalSpecularV(const SpecularEval& e, VF t) {
  const DF df;
  if constexpr (kKind == SpecularKind::kExact) {
    return PowUnit(t, e.n);
  } else if constexpr (kKind == SpecularKind::kCosK) {
    // γ = acos(t): the angle costs one Acos (a polynomial and a square root) per pixel.
    const VF g = hn::Acos(df, hn::Min(hn::Max(t, hn::Zero(df)), hn::Set(df, 1.0f)));
    const VF a = hn::Mul(hn::Set(df, e.scale), g);
    const auto inLobe = hn::Lt(a, hn::Set(df, kHalfPiF));
    const VF c = hn::Max(hn::Zero(df), hn::Cos(df, hn::IfThenElseZero(inLobe, a)));
    return hn::IfThenElseZero(inLobe, RaiseSpecularV(c, e));
  } else if constexpr (kKind == SpecularKind::kSchlick || kKind == SpecularKind::kSchlickK) {
    const VF d = hn::Add(hn::Mul(hn::Set(df, e.scale), hn::Sub(hn::Set(df, 1.0f), t)), t);
    const auto positive = hn::Gt(t, hn::Zero(df));
    const VF u = hn::Div(t, hn::IfThenElse(positive, d, hn::Set(df, 1.0f)));
    return hn::IfThenElseZero(positive, RaiseSpecularV(u, e));
  } else {
    const VF u = hn::Max(hn::Zero(df), hn::Sub(hn::Set(df, 1.0f),
                                               hn::Mul(hn::Set(df, e.scale), hn::Sub(hn::Set(df, 1.0f), t))));
    return RaiseSpecularV(u, e);
  }
}

// Calls fn(std::integral_constant<SpecularKind, K>{}) with the kind whose code evaluates
// `kind`: the one switch on the evaluator, outside every pixel loop. Kinds that share a
// form share an instantiation (schlick is schlick-k with k = 1; poly2 and poly3 are
// Lyon's form with other constants).
template <class Fn>
HWY_INLINE auto WithSpecularKind(SpecularKind kind, Fn&& fn) {
  using K = SpecularKind;
  switch (kind) {
    case K::kCosK: return fn(std::integral_constant<K, K::kCosK>{});
    case K::kSchlick:
    case K::kSchlickK: return fn(std::integral_constant<K, K::kSchlickK>{});
    case K::kPoly2:
    case K::kPoly3:
    case K::kLyon: return fn(std::integral_constant<K, K::kLyon>{});
    case K::kExact: break;
  }
  return fn(std::integral_constant<K, K::kExact>{});
}

}  // namespace fastshade::shade::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // FASTSHADE_SHADE_SPECULAR_INL_H_
