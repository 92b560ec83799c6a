// The specular evaluators' constants, names, error measures and the choice of `auto`.
#include "shade/specular.h"

#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <numbers>
#include <tuple>

#include "fastshade/error.h"
#include "shade/lighting.h"

namespace fastshade::shade {
namespace {

constexpr double kHalfPi = std::numbers::pi / 2;

bool TakesParam(SpecularKind kind) {
  return kind == SpecularKind::kCosK || kind == SpecularKind::kSchlickK || kind == SpecularKind::kLyon;
}

// k = a << s with a in {1, 3}: (cube, squarings); false for another k.
bool SplitPower(int k, int* cube, int* squarings) {
  if (k < 1 || k > 64) return false;
  int s = 0;
  while (k % 2 == 0) k /= 2, ++s;
  if (k != 1 && k != 3) return false;
  *cube = k == 3;
  *squarings = s;
  return true;
}

std::string ParamRule(SpecularKind kind) {
  if (kind == SpecularKind::kLyon) return "j must be an integer from 0 to 16";
  return "k must be 2^s or 3*2^s from 1 to 64 (1, 2, 3, 4, 6, 8, 12, 16, ...)";
}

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
    case SpecularKind::kPoly2: K = 2; break;
    case SpecularKind::kPoly3: K = 3; break;
    case SpecularKind::kLyon: K = std::ldexp(1.0, e.param); break;
    default: return k;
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

SpecularEval MakeSpecular(SpecularKind kind, int param, float n) {
  SpecularEval e;
  e.kind = kind;
  e.n = n;
  if (!TakesParam(kind)) {
    if (param != 0) throw Error(std::string("specular ") + ToString(kind) + " takes no parameter");
    switch (kind) {
      case SpecularKind::kSchlick: e.scale = n; break;
      case SpecularKind::kPoly2: e.scale = n / 2.0f, e.squarings = 1; break;
      case SpecularKind::kPoly3: e.scale = n / 3.0f, e.cube = 1; break;
      default: break;
    }
    return e;
  }
  e.param = param;
  if (kind == SpecularKind::kLyon) {
    if (param < 0 || param > 16) throw Error("specular lyon: " + ParamRule(kind));
    e.scale = std::ldexp(n, -param);
    e.squarings = param;
    return e;
  }
  if (!SplitPower(param, &e.cube, &e.squarings))
    throw Error(std::string("specular ") + ToString(kind) + ": " + ParamRule(kind) + ", not " + std::to_string(param));
  e.scale = kind == SpecularKind::kCosK ? std::sqrt(n / float(param)) : n / float(param);
  return e;
}

double EvalSpecularDouble(const SpecularEval& e, double n, double t) {
  t = std::min(std::max(t, 0.0), 1.0);
  switch (e.kind) {
    case SpecularKind::kExact:
      return std::pow(t, n);
    case SpecularKind::kCosK: {
      const double a = std::sqrt(n / e.param) * std::acos(t);
      return a < kHalfPi ? std::pow(std::max(0.0, std::cos(a)), e.param) : 0.0;
    }
    case SpecularKind::kSchlick:
    case SpecularKind::kSchlickK: {
      const double k = e.kind == SpecularKind::kSchlick ? 1 : e.param;
      const double m = n / k;
      return t > 0 ? std::pow(t / (m * (1 - t) + t), k) : 0.0;
    }
    case SpecularKind::kPoly2:
    case SpecularKind::kPoly3:
    case SpecularKind::kLyon: {
      const double K = e.kind == SpecularKind::kPoly2 ? 2 : e.kind == SpecularKind::kPoly3 ? 3 : std::ldexp(1.0, e.param);
      return std::pow(std::max(0.0, 1 - n * (1 - t) / K), K);
    }
  }
  return 0;
}

const char* ToString(SpecularKind kind) {
  switch (kind) {
    case SpecularKind::kExact: return "exact";
    case SpecularKind::kCosK: return "cosk";
    case SpecularKind::kSchlick: return "schlick";
    case SpecularKind::kSchlickK: return "schlick-k";
    case SpecularKind::kPoly2: return "poly2";
    case SpecularKind::kPoly3: return "poly3";
    case SpecularKind::kLyon: return "lyon";
  }
  return "?";
}

std::vector<int> TableParams(SpecularKind kind) {
  switch (kind) {
    case SpecularKind::kCosK:
    case SpecularKind::kSchlickK: return {1, 2, 3, 4, 6, 8};
    case SpecularKind::kLyon: return {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
    default: return {0};
  }
}

std::vector<int> CandidateParams(SpecularKind kind) {
  switch (kind) {
    case SpecularKind::kCosK:
    case SpecularKind::kSchlickK: return {1, 2, 3, 4, 6, 8, 12, 16, 24, 32, 48, 64};
    case SpecularKind::kLyon: return {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
    default: return {0};
  }
}

std::vector<std::string> SpecularNames() {
  std::vector<std::string> names;
  for (int k = 0; k < kNumSpecularKinds; ++k) names.push_back(ToString(SpecularKind(k)));
  names.push_back("auto");
  return names;
}

SpecularChoice ParseSpecular(const std::string& text) {
  const size_t colon = text.find(':');
  const std::string name = text.substr(0, colon);
  SpecularChoice c;
  auto list = [] {
    std::string s;
    for (const std::string& n : SpecularNames()) s += (s.empty() ? "" : ", ") + n;
    return s;
  };
  if (name == "auto") {
    if (colon != std::string::npos) throw Error("specular auto takes no parameter (set the tolerance instead)");
    c.isAuto = true;
    return c;
  }
  bool found = false;
  for (int k = 0; k < kNumSpecularKinds; ++k)
    if (name == ToString(SpecularKind(k))) c.kind = SpecularKind(k), found = true;
  if (!found) throw Error("unknown specular evaluator '" + text + "' (supported: " + list() + ")");
  if (colon == std::string::npos) return c;
  if (!TakesParam(c.kind)) throw Error(std::string("specular ") + name + " takes no parameter");
  const std::string p = text.substr(colon + 1);
  int value = -1;
  size_t used = 0;
  try {
    value = std::stoi(p, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != p.size() || p.empty()) throw Error("specular " + name + ": bad parameter '" + p + "' (" + ParamRule(c.kind) + ")");
  MakeSpecular(c.kind, value, 1.0f);  // validates
  if (value == 0 && c.kind != SpecularKind::kLyon) throw Error("specular " + name + ": " + ParamRule(c.kind));
  c.param = c.kind == SpecularKind::kLyon && value == 0 ? -1 : value;  // lyon:0 is a real choice
  return c;
}

SpecularErrors MeasureSpecularErrors(const SpecularEval& e, double n, int intervals) {
  SpecularErrors r;
  const std::vector<double> g = Grid(e, n, intervals);
  r.maxAbs = MaxOnGrid(e, n, g, std::numeric_limits<double>::infinity(), &r.argMax);
  const double sq = IntegrateGamma(e, n, [&](double x) { const double d = ErrorAt(e, n, x); return d * d; }, intervals);
  r.rms = std::sqrt(sq / kHalfPi);
  const double lobe = IntegrateGamma(e, n, [&](double x) { return EvalSpecularDouble(e, n, std::cos(x)) * std::sin(x); },
                                     intervals);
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

double SpecularCost(SpecularKind kind, int param) {
  // Each form's time per SIMD evaluation as `fastshade brdf` prints it, over exact's: a
  // base per form plus a step per multiply (a cube is two), which orders the candidates
  // for `auto` (docs/SPECULAR.md, "Cost"). cosk includes γ = acos(t) and a cos.
  int cube = 0, squarings = 0;
  switch (kind) {
    case SpecularKind::kExact: return 1.0;
    case SpecularKind::kCosK:
      SplitPower(param, &cube, &squarings);
      return 0.80 + 0.02 * (2 * cube + squarings);
    case SpecularKind::kSchlick: return 0.085;
    case SpecularKind::kSchlickK:
      SplitPower(param, &cube, &squarings);
      return 0.085 + 0.02 * (2 * cube + squarings);
    case SpecularKind::kPoly2: return 0.075 + 0.02;
    case SpecularKind::kPoly3: return 0.075 + 0.04;
    case SpecularKind::kLyon: return 0.075 + 0.02 * param;
  }
  return 1.0;
}

double SpecularFloatSlack(const SpecularEval& e) {
  const int degree = (e.cube ? 3 : 1) << e.squarings;
  return 2e-5 + 1.2e-7 * degree;
}

int ChooseSpecularParam(SpecularKind kind, float n, float tolerance, bool* meets) {
  static std::mutex mutex;
  static std::map<std::tuple<int, float, float>, std::pair<int, bool>> cache;
  const auto key = std::make_tuple(int(kind), n, tolerance);
  {
    std::lock_guard<std::mutex> lock(mutex);
    const auto it = cache.find(key);
    if (it != cache.end()) {
      if (meets) *meets = it->second.second;
      return it->second.first;
    }
  }
  std::vector<int> params = CandidateParams(kind);
  std::stable_sort(params.begin(), params.end(),
                   [&](int a, int b) { return SpecularCost(kind, a) < SpecularCost(kind, b); });
  int chosen = params.front(), best = params.front();
  bool ok = false;
  double bestErr = std::numeric_limits<double>::infinity();
  for (int p : params) {
    const SpecularEval e = MakeSpecular(kind, p, n);
    // Below the tolerance by the float rounding's bound and a relative 1e-3 for the grid.
    const double limit = double(tolerance) * (1 - 1e-3) - SpecularFloatSlack(e);
    const double err = kind == SpecularKind::kExact ? 0.0 : SpecularMaxError(e, n, 1024, limit);
    if (err <= limit) {
      chosen = p, ok = true;
      break;
    }
    if (err < bestErr) bestErr = err, best = p;
  }
  if (!ok) {
    // The most accurate: measure every candidate fully.
    bestErr = std::numeric_limits<double>::infinity();
    for (int p : params) {
      const double err = SpecularMaxError(MakeSpecular(kind, p, n), n, 1024, std::numeric_limits<double>::infinity());
      if (err < bestErr) bestErr = err, best = p;
    }
    chosen = best;
  }
  {
    std::lock_guard<std::mutex> lock(mutex);
    cache[key] = {chosen, ok};
  }
  if (meets) *meets = ok;
  return chosen;
}

SpecularEval ChooseAutoSpecular(float n, float tolerance) {
  SpecularEval best = MakeSpecular(SpecularKind::kExact, 0, n);
  double bestCost = SpecularCost(SpecularKind::kExact, 0);
  for (int k = 0; k < kNumSpecularKinds; ++k) {
    const SpecularKind kind = SpecularKind(k);
    bool meets = false;
    const int p = ChooseSpecularParam(kind, n, tolerance, &meets);
    if (meets && SpecularCost(kind, p) < bestCost) best = MakeSpecular(kind, p, n), bestCost = SpecularCost(kind, p);
  }
  return best;
}

SpecularKind ResolveFrameSpecular(const std::string& name, float tolerance, DefaultSpecular byDefault,
                                  const std::vector<float>& exponents, std::vector<SpecularEval>* specs) {
  if (!(tolerance > 0.0f && tolerance <= 1.0f))
    throw Error("specular tolerance must be in (0, 1], not " + std::to_string(tolerance));
  SpecularChoice choice;
  if (name.empty()) choice.isAuto = byDefault == DefaultSpecular::kAuto;
  else choice = ParseSpecular(name);
  specs->clear();
  if (!choice.isAuto) {
    for (float n : exponents) {
      const int p = choice.param == -1 ? 0
                    : choice.param   ? choice.param
                    : TakesParam(choice.kind) ? ChooseSpecularParam(choice.kind, n, tolerance)
                                              : 0;
      specs->push_back(MakeSpecular(choice.kind, p, n));
    }
    return choice.kind;
  }
  // auto: the kind of least total cost that meets the tolerance for every exponent.
  SpecularKind bestKind = SpecularKind::kExact;
  double bestCost = std::numeric_limits<double>::infinity();
  for (int k = 0; k < kNumSpecularKinds; ++k) {
    const SpecularKind kind = SpecularKind(k);
    double cost = 0;
    bool all = true;
    for (float n : exponents) {
      bool meets = false;
      const int p = ChooseSpecularParam(kind, n, tolerance, &meets);
      all = all && meets;
      cost += SpecularCost(kind, p);
    }
    if (all && cost < bestCost) bestCost = cost, bestKind = kind;
  }
  for (float n : exponents) {
    const int p = TakesParam(bestKind) ? ChooseSpecularParam(bestKind, n, tolerance) : 0;
    specs->push_back(MakeSpecular(bestKind, p, n));
  }
  return bestKind;
}

}  // namespace fastshade::shade

// ---- the frame (lighting.h) ----

namespace fastshade::shade {

SpecularKind ResolveSpecular(const std::string& name, float tolerance, DefaultSpecular byDefault,
                             std::vector<FrameMaterial>* materials) {
  std::vector<float> exponents;
  for (const FrameMaterial& m : *materials) exponents.push_back(m.shininess);
  std::vector<SpecularEval> specs;
  SpecularKind kind;
  try {
    kind = ResolveFrameSpecular(name, tolerance, byDefault, exponents, &specs);
  } catch (const Error& e) {
    throw Error(std::string("scene: ") + e.what());
  }
  for (size_t i = 0; i < materials->size(); ++i) (*materials)[i].spec = specs[i];
  return kind;
}

}  // namespace fastshade::shade
