// The error analysis of the specular evaluators over γ in [0, π/2] (double): what `fastshade
// brdf` tabulates and what the run-time choice of a parameter (specular.cc) is held to.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "shade/specular.h"

namespace fastshade::shade {
namespace {

constexpr double kHalfPi = std::numbers::pi / 2;

// The evaluator's kinks in γ (where a max(0, .) or the cut at π/2 switches), in (0, π/2).
std::vector<double> Kinks(const SpecularEval& e, double n) {
  std::vector<double> k;
  double K = 0;
  switch (e.kind) {
    case SpecularKind::kCosK: {
      const double g = kHalfPi / std::sqrt(n / e.param);
      if (g > 0 && g < kHalfPi) k.push_back(g);
      return k;
    }
    case SpecularKind::kPoly2:
      K = 2;
      break;
    case SpecularKind::kPoly3:
      K = 3;
      break;
    case SpecularKind::kLyon:
      K = std::ldexp(1.0, e.param);
      break;
    default:
      return k;
  }
  const double t0 = 1 - K / n;
  if (t0 > 0 && t0 < 1) k.push_back(std::acos(t0));
  return k;
}

// The grid of γ: uniform over [0, π/2], uniform over the lobe [0, 10/sqrt(n)], the kinks.
std::vector<double> Grid(const SpecularEval& e, double n, int intervals) {
  std::vector<double> g;
  g.reserve(size_t(2 * intervals + 4));
  for (int i = 0; i <= intervals; ++i) g.push_back(kHalfPi * i / intervals);
  const double lobe = n > 0 ? std::min(kHalfPi, 10 / std::sqrt(n)) : kHalfPi;
  if (lobe < kHalfPi)
    for (int i = 1; i < intervals; ++i) g.push_back(lobe * i / intervals);
  for (double k : Kinks(e, n)) g.push_back(k);
  std::sort(g.begin(), g.end());
  g.erase(std::unique(g.begin(), g.end()), g.end());
  return g;
}

double ErrorAt(const SpecularEval& e, double n, double gamma) {
  const double t = std::cos(gamma);
  return EvalSpecularDouble(e, n, t) - std::pow(t, n);
}

// Max of |error| on [a, b] by golden-section search (the error is smooth in between).
double RefineMax(const SpecularEval& e, double n, double a, double b, double* arg) {
  const double r = (std::sqrt(5.0) - 1) / 2;
  double x1 = b - r * (b - a), x2 = a + r * (b - a);
  double f1 = std::abs(ErrorAt(e, n, x1)), f2 = std::abs(ErrorAt(e, n, x2));
  for (int i = 0; i < 60 && b - a > 1e-13; ++i) {
    if (f1 < f2) {
      a = x1, x1 = x2, f1 = f2;
      x2 = a + r * (b - a), f2 = std::abs(ErrorAt(e, n, x2));
    } else {
      b = x2, x2 = x1, f2 = f1;
      x1 = b - r * (b - a), f1 = std::abs(ErrorAt(e, n, x1));
    }
  }
  *arg = f1 > f2 ? x1 : x2;
  return std::max(f1, f2);
}

// Max |error| over the grid, refined in the two cells beside the best point.
double MaxOnGrid(const SpecularEval& e, double n, const std::vector<double>& g, double stopAbove, double* arg) {
  size_t best = 0;
  double bestErr = -1;
  for (size_t i = 0; i < g.size(); ++i) {
    const double err = std::abs(ErrorAt(e, n, g[i]));
    if (err > bestErr) bestErr = err, best = i;
    if (bestErr > stopAbove) {
      *arg = g[i];
      return bestErr;
    }
  }
  *arg = g[best];
  double a = 0;
  if (best > 0) {
    const double m = RefineMax(e, n, g[best - 1], g[best], &a);
    if (m > bestErr) bestErr = m, *arg = a;
  }
  if (best + 1 < g.size()) {
    const double m = RefineMax(e, n, g[best], g[best + 1], &a);
    if (m > bestErr) bestErr = m, *arg = a;
  }
  return bestErr;
}

// Composite Simpson of f over [a, b] with m (even) intervals.
template <class F>
double Simpson(F&& f, double a, double b, int m) {
  if (!(b > a)) return 0;
  const double h = (b - a) / m;
  double s = f(a) + f(b);
  for (int i = 1; i < m; ++i) s += (i % 2 ? 4 : 2) * f(a + h * i);
  return s * h / 3;
}

// ∫_0^{π/2} f(γ) dγ, split at the kinks and the end of the lobe.
template <class F>
double IntegrateGamma(const SpecularEval& e, double n, F&& f, int intervals) {
  std::vector<double> breaks = Kinks(e, n);
  const double lobe = n > 0 ? std::min(kHalfPi, 10 / std::sqrt(n)) : kHalfPi;
  breaks.push_back(0);
  breaks.push_back(lobe);
  breaks.push_back(kHalfPi);
  std::sort(breaks.begin(), breaks.end());
  const int m = std::max(2, intervals / 2 * 2);
  double sum = 0;
  for (size_t i = 0; i + 1 < breaks.size(); ++i) sum += Simpson(f, breaks[i], breaks[i + 1], m);
  return sum;
}

}  // namespace

SpecularErrors MeasureSpecularErrors(const SpecularEval& e, double n, int intervals) {
  SpecularErrors r;
  const std::vector<double> g = Grid(e, n, intervals);
  r.maxAbs = MaxOnGrid(e, n, g, std::numeric_limits<double>::infinity(), &r.argMax);
  const double sq = IntegrateGamma(
      e, n,
      [&](double x) {
        const double d = ErrorAt(e, n, x);
        return d * d;
      },
      intervals);
  r.rms = std::sqrt(sq / kHalfPi);
  const double lobe = IntegrateGamma(
      e, n, [&](double x) { return EvalSpecularDouble(e, n, std::cos(x)) * std::sin(x); }, intervals);
  const double exactLobe = 1 / (n + 1);  // ∫ cos^n γ sin γ dγ over [0, π/2]
  r.integralRel = (lobe - exactLobe) / exactLobe;
  // Inside the half maximum of the exact lobe.
  const double gh = std::acos(std::pow(0.5, 1 / n));
  for (int i = 0; i <= intervals; ++i) {
    const double x = gh * i / intervals, t = std::cos(x);
    r.maxRelHalf = std::max(r.maxRelHalf, std::abs(EvalSpecularDouble(e, n, t) / std::pow(t, n) - 1));
  }
  // The half-maximum angle of the approximation (every form decreases with γ).
  double lo = 0, hi = kHalfPi;
  for (int i = 0; i < 100; ++i) {
    const double mid = (lo + hi) / 2;
    (EvalSpecularDouble(e, n, std::cos(mid)) > 0.5 ? lo : hi) = mid;
  }
  r.fwhmRel = lo / gh - 1;
  return r;
}

double SpecularMaxError(const SpecularEval& e, double n, int intervals, double stopAbove) {
  double arg = 0;
  return MaxOnGrid(e, n, Grid(e, n, intervals), stopAbove, &arg);
}

}  // namespace fastshade::shade
