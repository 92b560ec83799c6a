// The specular evaluators' constants and names, their cost model, and the run-time choice of
// a parameter and of `auto` (the error analysis they choose by: specular_error.cc).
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

// The cost model `auto` and a bare evaluator name choose by: one SIMD evaluation relative to
// exact's, a base per form plus kCostPerMultiply per multiply of its power u^k (a cube is
// two). The constants come from `fastshade brdf`'s timing (docs/SPECULAR.md, "Cost"); they
// only order the candidates, so their rounding changes no choice. cosk's base includes
// γ = acos(t) and a cos.
constexpr double kCostPerMultiply = 0.02;
constexpr double kBaseCost[kNumSpecularKinds] = {
    1.0,    // exact
    0.80,   // cosk
    0.085,  // schlick
    0.085,  // schlick-k
    0.075 + kCostPerMultiply,      // poly2: one multiply
    0.075 + 2 * kCostPerMultiply,  // poly3: two
    0.075,  // lyon: plus one multiply per squaring
};

double SpecularCost(SpecularKind kind, int param) {
  int cube = 0, squarings = 0;
  switch (kind) {
    case SpecularKind::kCosK:
    case SpecularKind::kSchlickK:
      SplitPower(param, &cube, &squarings);
      return kBaseCost[int(kind)] + kCostPerMultiply * (2 * cube + squarings);
    case SpecularKind::kLyon: return kBaseCost[int(kind)] + kCostPerMultiply * param;
    default: return kBaseCost[int(kind)];
  }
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
