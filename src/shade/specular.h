// Evaluators of the specular power cos^n(γ) = t^n, t = cos γ = max(0, N·H), METHODS.md §5,
// in scalar form, and what the renderer and `fastshade brdf` need to pick and measure them.
// The SIMD forms are in specular-inl.h and compute the same float operations in the same
// order (the transcendental functions aside: Highway's Acos/Cos/Exp/Log against std::).
//
//   exact       t^n (std::pow; exp(n·log t) in SIMD)
//   cosk k      cos^k(sqrt(n/k)·γ), γ = acos t, 0 once sqrt(n/k)·γ >= π/2   (§5a)
//   schlick     t / (n − n·t + t)                                          (§5b, Schlick 1994)
//   schlick-k k [t / (m − m·t + t)]^k, m = n/k                             (§5b, the paper's form)
//   poly2       max(0, 1 − n(1−t)/2)^2                                     (§5c)
//   poly3       max(0, 1 − n(1−t)/3)^3                                     (§5c)
//   lyon j      max(0, 1 − n(1−t)/2^j)^(2^j), by j squarings               (Lyon 1993)
//
// k is 1, 2, 3, 4, 6, 8, ... (any 2^s or 3·2^s up to 64): u^k is u or u·u·u, then s
// squarings. poly2 is the same function as lyon j=1; poly3 is the odd-degree one.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "fastshade/scene.h"
#include "shade/methods.h"

namespace fastshade::shade {

enum class SpecularKind : uint8_t { kExact, kCosK, kSchlick, kSchlickK, kPoly2, kPoly3, kLyon };
inline constexpr int kNumSpecularKinds = 7;

// One evaluator with its constants for one exponent n.
struct SpecularEval {
  SpecularKind kind = SpecularKind::kExact;
  int param = 0;       // k (cosk, schlick-k) or j (lyon); 0 for the others
  float n = 0;         // the exponent (exact evaluates t^n with it)
  float scale = 0;     // cosk sqrt(n/k); schlick n; schlick-k n/k; poly2 n/2; poly3 n/3; lyon n/2^j
  int cube = 0;        // 1: the base is cubed first (k = 3·2^s)
  int squarings = 0;   // then squared this many times
};

// The evaluator `kind` with parameter `param` (0 where it has none) for exponent n.
// Throws Error for a parameter the evaluator does not take.
SpecularEval MakeSpecular(SpecularKind kind, int param, float n);

// ---- scalar float evaluation (the reference, and per vertex / per triangle) ----

// u^k for k = (cube ? 3 : 1) << squarings, as the SIMD form: (u*u)*u, then squarings.
inline float RaiseSpecular(float u, const SpecularEval& e) {
  if (e.cube) u = (u * u) * u;
  for (int s = 0; s < e.squarings; ++s) u = u * u;
  return u;
}

inline constexpr float kHalfPiF = 1.57079632679489662f;

inline float EvalSpecular(const SpecularEval& e, float t) {
  switch (e.kind) {
    case SpecularKind::kExact:
      return std::pow(t, e.n);
    case SpecularKind::kCosK: {
      const float g = std::acos(std::min(std::max(t, 0.0f), 1.0f));
      const float a = e.scale * g;
      if (!(a < kHalfPiF)) return 0.0f;
      return RaiseSpecular(std::max(0.0f, std::cos(a)), e);
    }
    case SpecularKind::kSchlick:
    case SpecularKind::kSchlickK: {
      // d = m(1−t) + t >= t, so d > 0 wherever t > 0.
      const float d = e.scale * (1.0f - t) + t;
      return t > 0.0f ? RaiseSpecular(t / d, e) : 0.0f;
    }
    case SpecularKind::kPoly2:
    case SpecularKind::kPoly3:
    case SpecularKind::kLyon:
      return RaiseSpecular(std::max(0.0f, 1.0f - e.scale * (1.0f - t)), e);
  }
  return 0.0f;
}

// ---- the same functions in double, for the error analysis ----
double EvalSpecularDouble(const SpecularEval& e, double n, double t);

// ---- names ----
const char* ToString(SpecularKind kind);
// Parameters the error table lists for an evaluator (k, or j for lyon; {0} for none).
std::vector<int> TableParams(SpecularKind kind);
// Every evaluator name accepted by --specular: exact, cosk, ..., lyon, auto.
std::vector<std::string> SpecularNames();

// A parsed --specular / "specular" value: NAME or NAME:PARAM (cosk:3, lyon:7), or auto.
struct SpecularChoice {
  bool isAuto = false;
  SpecularKind kind = SpecularKind::kExact;
  int param = 0;  // 0: chosen from the tolerance
};
// Throws Error with a message listing the names for an unknown one or a bad parameter.
SpecularChoice ParseSpecular(const std::string& text);

// ---- error measures over γ in [0, π/2] (double; t = cos γ) ----
struct SpecularErrors {
  double maxAbs = 0;       // max |approx − t^n|
  double argMax = 0;       // γ where it is reached (radians)
  double rms = 0;          // sqrt(mean over γ of (approx − t^n)^2), γ uniform on [0, π/2]
  double integralRel = 0;  // (∫ approx sinγ dγ − ∫ t^n sinγ dγ) / ∫ t^n sinγ dγ: lobe energy
  double maxRelHalf = 0;   // max |approx/t^n − 1| where t^n >= 1/2 (inside the half-maximum)
  double fwhmRel = 0;      // relative error of the γ of half maximum (lobe width)
};
// `intervals` sets the grid (two uniform grids, the whole range and the lobe, plus the
// kinks of the evaluator), refined around the maximum.
SpecularErrors MeasureSpecularErrors(const SpecularEval& e, double n, int intervals = 1 << 14);
// Max abs error only, stopping early once it exceeds `stopAbove` (then the value returned
// is only known to be > stopAbove).
double SpecularMaxError(const SpecularEval& e, double n, int intervals, double stopAbove);

// ---- choosing ----
// Relative cost of one SIMD evaluation (exact = 1), from what `fastshade brdf` times
// (docs/SPECULAR.md, "Cost"); one table for every target, since the forms rank alike on
// each. `auto` orders its candidates by it. cosk includes obtaining γ by acos.
double SpecularCost(SpecularKind kind, int param);

// Candidate (kind, param) pairs that `auto` and a bare evaluator name choose among.
std::vector<int> CandidateParams(SpecularKind kind);

// The cheapest parameter of `kind` whose max abs error for exponent n is at most
// `tolerance`; where none is, the most accurate parameter. `*meets` tells which.
// Results are cached (thread-safe).
int ChooseSpecularParam(SpecularKind kind, float n, float tolerance, bool* meets = nullptr);
// The most float evaluation can add to the double error of `e` (specular.h's float forms
// against t^n of the same float t): 2e-5, plus 1.2e-7 per degree of the power, since each
// of the k factors of u^k carries u's rounding (lyon j = 10: 1.2e-4).
double SpecularFloatSlack(const SpecularEval& e);

// The cheapest evaluator and parameter meeting `tolerance` for exponent n.
SpecularEval ChooseAutoSpecular(float n, float tolerance);

// For a frame: one evaluator kind for all materials (the Phong span shader takes the kind
// as a template parameter), each material with its own parameter and constants for its n.
// `name` is the scene's specular setting ("": `byDefault`, the method's default of
// shade/methods.h: exact pow for the references and the per-vertex and per-face models,
// whose power is cheap; auto for the accelerated Phong methods). Fills specs (one per
// exponent) and returns the kind. Throws Error for a bad name or tolerance.
SpecularKind ResolveFrameSpecular(const std::string& name, float tolerance, DefaultSpecular byDefault,
                                  const std::vector<float>& exponents, std::vector<SpecularEval>* specs);

// ---- SIMD (dynamic dispatch, the best target, or the one a test forces) ----
// out[i] = the evaluator at t[i], i < count.
void EvalSpecularSimd(const SpecularEval& e, const float* t, float* out, size_t count);
// out[i] = acos(t[i]) for the whole vectors of count (timing what cosk's angle costs).
void AcosSimd(const float* t, float* out, size_t count);

}  // namespace fastshade::shade
