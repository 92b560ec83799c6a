#!/usr/bin/env python3
"""Frame time of Phong (method exact) with each specular evaluator against exact pow, the
numbers of docs/SPECULAR.md. Runs `fastshade bench` round-robin over the evaluators (so a
noisy machine slows all of them alike) and reports the best median of the rounds.

  bench/specular_bench.py BUILD_DIR [--rounds 5] [--frames 30] [--threads 1 2] [--shininess 64 100 1000]
"""
import argparse, json, os, subprocess, sys

here = os.path.dirname(os.path.abspath(__file__))
EVALUATORS = ["exact", "auto", "lyon", "poly2", "poly3", "schlick", "schlick-k", "cosk:3", "cosk"]


def bench(cli, model, spec, shininess, threads, frames):
    cmd = [cli, "bench", model, "--shading", "phong", "--method", "exact", "--specular", spec,
           "--shininess", str(shininess), "--threads", str(threads), "--frames", str(frames), "--json"]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--frames", type=int, default=30)
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--shininess", type=float, nargs="+", default=[64, 100, 1000])
    ap.add_argument("--models", nargs="+", default=["bunny.obj", "sphere960.obj"])
    a = ap.parse_args()
    cli = os.path.join(a.build, "fastshade")
    print("| model | n | threads | evaluator | median ms | min ms | speedup (median) | speedup (min) |")
    print("|-------|--:|--------:|-----------|----------:|-------:|-----------------:|--------------:|")
    for model in a.models:
        path = os.path.join(here, "models", model)
        for n in a.shininess:
            for t in a.threads:
                med, mn = {}, {}
                for _ in range(a.rounds):
                    for spec in EVALUATORS:
                        r = bench(cli, path, spec, n, t, a.frames)
                        med[spec] = min(med.get(spec, 1e30), r["median_ms"])
                        mn[spec] = min(mn.get(spec, 1e30), r["min_ms"])
                for spec in EVALUATORS:
                    print("| %s | %g | %d | %s | %.3f | %.3f | %.3fx | %.3fx |" % (model, n, t, spec, med[spec], mn[spec],
                          med["exact"] / med[spec], mn["exact"] / mn[spec]))
                sys.stdout.flush()


if __name__ == "__main__":
    main()
