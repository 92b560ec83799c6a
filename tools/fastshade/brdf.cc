// fastshade brdf: how well the cheaper specular powers (METHODS.md §5, shade/specular.h)
// approximate cos^n(γ), and what one SIMD evaluation costs; the samples of its plots
// (bench/plot_brdf.py).
//   fastshade brdf [--csv] [--tolerance T] [--bench-ms MS]
//   fastshade brdf --samples [--n N] [--tolerance T]
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "cli.h"
#include "shade/specular.h"

namespace fastshade::cli {
namespace {

using shade::SpecularEval;
using shade::SpecularKind;

const std::vector<double> kTableN = {1, 2, 4, 8, 16, 32, 64, 128, 256, 512, 1000};
const std::vector<SpecularKind> kKinds = {SpecularKind::kExact,    SpecularKind::kCosK,  SpecularKind::kSchlick,
                                          SpecularKind::kSchlickK, SpecularKind::kPoly2, SpecularKind::kPoly3,
                                          SpecularKind::kLyon};

struct Row {
  SpecularKind kind;
  int param;
  double n;
  shade::SpecularErrors err;
  double ns = 0;
};

std::string ParamText(SpecularKind kind, int param) {
  const bool has = kind == SpecularKind::kCosK || kind == SpecularKind::kSchlickK || kind == SpecularKind::kLyon;
  return has ? std::to_string(param) : "";
}

std::string Label(SpecularKind kind, int param) {
  const std::string p = ParamText(kind, param);
  if (p.empty()) return shade::ToString(kind);
  return std::string(shade::ToString(kind)) + (kind == SpecularKind::kLyon ? " j=" : " k=") + p;
}

// ns per SIMD evaluation: the best of three runs of about `ms` each over 2048 values of
// t (uniform in γ), single-threaded, on the dispatched target.
double TimeNs(const std::function<void(const float*, float*, size_t)>& fn, double ms) {
  constexpr size_t kCount = 2048;
  std::vector<float> t(kCount), out(kCount);
  for (size_t i = 0; i < kCount; ++i) t[i] = float(std::cos(std::numbers::pi / 2 * double(i) / kCount));
  double best = 1e300;
  for (int rep = 0; rep < 3; ++rep) {
    size_t calls = 0;
    const auto t0 = std::chrono::steady_clock::now();
    double elapsed = 0;
    do {
      for (int i = 0; i < 16; ++i) fn(t.data(), out.data(), kCount);
      calls += 16;
      elapsed = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
    } while (elapsed < ms * 1e6 / 3);
    best = std::min(best, elapsed / double(calls * kCount));
  }
  return best;
}

// `--samples`: what bench/plot_brdf.py draws, as CSV rows
//   panel,evaluator,param,n,tolerance,gamma_deg,value
// panel "curve": the power at gamma_deg for exponent n (--n), of exact, of cosk with the
// paper's k = 1 and 3, and of the others with the parameter they choose at the tolerance,
// gamma until the exact lobe is below 1e-3, with room for the tails; panel "max_error": the
// max abs error over gamma in [0, 90] against n (gamma_deg empty) for fixed parameters,
// whose dips to 0 are where a form is exact.
void PrintSamples(const BrdfOptions& o) {
  const double n = o.plotN;
  const std::vector<std::pair<SpecularKind, int>> curves = {
      {SpecularKind::kExact, 0},
      {SpecularKind::kCosK, 1},
      {SpecularKind::kCosK, 3},
      {SpecularKind::kSchlick, 0},
      {SpecularKind::kSchlickK,
       shade::ChooseSpecularParam(SpecularKind::kSchlickK, float(n), o.tolerance)},
      {SpecularKind::kPoly2, 0},
      {SpecularKind::kPoly3, 0},
      {SpecularKind::kLyon,
       shade::ChooseSpecularParam(SpecularKind::kLyon, float(n), o.tolerance)}};
  const double gEnd = std::min(90.0, 1.6 * std::acos(std::pow(1e-3, 1 / n)) * 180 / std::numbers::pi);
  const int samples = 1200;
  std::printf("panel,evaluator,param,n,tolerance,gamma_deg,value\n");
  for (const auto& [kind, param] : curves) {
    const SpecularEval e = shade::MakeSpecular(kind, param, float(n));
    for (int i = 0; i <= samples; ++i) {
      const double gamma = gEnd * i / samples;
      const double v = shade::EvalSpecularDouble(e, n, std::cos(gamma * std::numbers::pi / 180));
      std::printf("curve,%s,%s,%g,%.9g,%.9g,%.9g\n", shade::ToString(kind),
                  ParamText(kind, param).c_str(), n, double(o.tolerance), gamma, v);
    }
  }
  const std::vector<std::pair<SpecularKind, int>> fixed = {
      {SpecularKind::kCosK, 1},     {SpecularKind::kCosK, 3},     {SpecularKind::kSchlick, 0},
      {SpecularKind::kSchlickK, 2}, {SpecularKind::kSchlickK, 8}, {SpecularKind::kPoly2, 0},
      {SpecularKind::kPoly3, 0},    {SpecularKind::kLyon, 4},     {SpecularKind::kLyon, 8}};
  std::vector<double> ns;
  for (int i = 0; i <= 40; ++i) ns.push_back(std::min(1000.0, std::pow(2.0, i / 4.0)));
  std::vector<double> err(fixed.size() * ns.size());
  tbb::parallel_for(size_t(0), err.size(), [&](size_t i) {
    const auto& [kind, param] = fixed[i / ns.size()];
    const double nv = ns[i % ns.size()];
    err[i] = shade::SpecularMaxError(shade::MakeSpecular(kind, param, float(nv)), nv, 2048, 1e300);
  });
  for (size_t i = 0; i < err.size(); ++i) {
    const auto& [kind, param] = fixed[i / ns.size()];
    std::printf("max_error,%s,%s,%.9g,%.9g,,%.9g\n", shade::ToString(kind),
                ParamText(kind, param).c_str(), ns[i % ns.size()], double(o.tolerance), err[i]);
  }
}

}  // namespace

int RunBrdf(const BrdfOptions& o) {
  if (o.samples) {
    PrintSamples(o);
    return 0;
  }
  std::vector<Row> rows;
  for (SpecularKind kind : kKinds)
    for (int p : shade::TableParams(kind))
      for (double n : kTableN) rows.push_back({kind, p, n, {}, 0});
  tbb::parallel_for(size_t(0), rows.size(), [&](size_t i) {
    rows[i].err = shade::MeasureSpecularErrors(shade::MakeSpecular(rows[i].kind, rows[i].param, float(rows[i].n)),
                                               rows[i].n);
  });
  // Cost does not depend on n (no evaluator branches on its data): timed once per
  // evaluator and parameter with n = 64.
  std::map<std::pair<int, int>, double> ns;
  if (o.benchMs > 0) {
    for (Row& r : rows) {
      const auto key = std::make_pair(int(r.kind), r.param);
      if (!ns.count(key)) {
        const SpecularEval e = shade::MakeSpecular(r.kind, r.param, 64.0f);
        ns[key] = TimeNs([&](const float* t, float* out, size_t c) { shade::EvalSpecularSimd(e, t, out, c); }, o.benchMs);
      }
      r.ns = ns[key];
    }
  }
  const std::string target = ActiveSimdTarget();

  if (o.csv) {
    std::printf("evaluator,param,n,max_abs_error,rms_error,integral_error,ns_per_eval\n");
    for (const Row& r : rows)
      std::printf("%s,%s,%g,%.9g,%.9g,%.9g,%.4f\n", shade::ToString(r.kind), ParamText(r.kind, r.param).c_str(), r.n,
                  r.err.maxAbs, r.err.rms, r.err.integralRel, r.ns);
  } else {
    std::printf("Specular power evaluators against cos^n(gamma), gamma in [0, pi/2] (docs/SPECULAR.md)\n");
    std::printf("max_abs: max |approx - exact|; rms: over gamma uniform; integral: relative error of the lobe\n");
    std::printf("integral of f(gamma) sin(gamma); ns/eval: one SIMD evaluation (%s, one thread)\n\n", target.c_str());
    for (double n : kTableN) {
      std::printf("n = %g\n  %-14s %12s %12s %12s %9s\n", n, "evaluator", "max_abs", "rms", "integral", "ns/eval");
      for (const Row& r : rows)
        if (r.n == n)
          std::printf("  %-14s %12.3e %12.3e %+12.3e %9.3f\n", Label(r.kind, r.param).c_str(), r.err.maxAbs, r.err.rms,
                      r.err.integralRel, r.ns);
      std::printf("\n");
    }
    if (o.benchMs > 0) {
      const double acosNs = TimeNs([](const float* t, float* out, size_t c) { shade::AcosSimd(t, out, c); }, o.benchMs);
      std::printf("gamma = acos(t) alone (what cosk pays for the angle): %.3f ns per evaluation\n\n", acosNs);
    }
    std::printf("auto at tolerance %.6g (max abs error), and the cheapest parameter of cosk, schlick-k and lyon\n"
                "that meets it (of k = 1, 2, 3, 4, 6, 8, 12, ..., 64 and j = 0..12; none: no parameter does):\n",
                double(o.tolerance));
    std::printf("  %6s  %-14s %12s  %-7s %-11s %-7s %s\n", "n", "auto picks", "max_abs", "cosk k", "schlick-k k",
                "lyon j", "paper's k = log2(n)-2");
    for (double n : kTableN) {
      const SpecularEval e = shade::ChooseAutoSpecular(float(n), o.tolerance);
      auto pick = [&](SpecularKind kind) {
        bool meets = false;
        const int p = shade::ChooseSpecularParam(kind, float(n), o.tolerance, &meets);
        return meets ? std::to_string(p) : std::string("none");
      };
      std::printf("  %6g  %-14s %12.3e  %-7s %-11s %-7s %.2f\n", n, Label(e.kind, e.param).c_str(),
                  shade::MeasureSpecularErrors(e, n).maxAbs, pick(SpecularKind::kCosK).c_str(),
                  pick(SpecularKind::kSchlickK).c_str(), pick(SpecularKind::kLyon).c_str(), std::log2(n) - 2);
    }
    std::printf("\nThe paper's claim (METHODS.md 5a): \"relative error 3%% with k = 1 and 3\", under each measure:\n");
    std::printf("  %6s %-8s %10s %14s %12s %12s\n", "n", "cosk", "max_abs", "max_rel_half", "integral", "fwhm");
    for (double n : kTableN)
      for (int k : {1, 3}) {
        const shade::SpecularErrors e = shade::MeasureSpecularErrors(shade::MakeSpecular(SpecularKind::kCosK, k, float(n)), n);
        std::printf("  %6g k=%-6d %10.4f %14.4f %+12.4f %+12.4f\n", n, k, e.maxAbs, e.maxRelHalf, e.integralRel,
                    e.fwhmRel);
      }
    std::printf("  max_rel_half: max relative error where exact >= 1/2; fwhm: relative error of the half-maximum angle\n");
  }
  return 0;
}

}  // namespace fastshade::cli
