#!/usr/bin/env python3
"""Whole-process times of two fastshade builds, in alternating blocks: `--version` (the
start alone) and `thumbnail` of one model (default assimp-testmodels' WusonOBJ.obj, the
thumbnail issue's figure).

  python3 bench/startup_ab.py BASE_BINARY NEW_BINARY [--model FILE] [--blocks 12] [--runs 15]

Prints, per command and build, the median of the blocks' medians and the smallest block
median (on a shared VM the smallest moves least). Each run is a fork and exec from Python,
which adds about a millisecond to every figure alike."""
import argparse
import statistics
import subprocess
import time


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("base")
    ap.add_argument("new")
    ap.add_argument("--model", default="/usr/share/assimp/models/OBJ/WusonOBJ.obj")
    ap.add_argument("--size", default="256")
    ap.add_argument("--blocks", type=int, default=12)
    ap.add_argument("--runs", type=int, default=15)
    args = ap.parse_args()
    cmds = {}
    for label, binary in (("base", args.base), ("new", args.new)):
        cmds[f"{label} --version"] = [binary, "--version"]
        cmds[f"{label} thumbnail"] = [binary, "thumbnail", "-s", args.size, args.model, f"/tmp/startup_ab_{label}.png"]
    times = {k: [] for k in cmds}
    for block in range(args.blocks):
        order = list(cmds) if block % 2 == 0 else list(reversed(list(cmds)))
        for k in order:
            runs = []
            for _ in range(args.runs):
                t = time.perf_counter()
                subprocess.run(cmds[k], stdout=subprocess.DEVNULL, check=True)
                runs.append((time.perf_counter() - t) * 1000)
            times[k].append(statistics.median(runs))
    for k, v in times.items():
        print(f"{k:18s} median {statistics.median(v):6.1f} ms   smallest block median {min(v):6.1f} ms")


if __name__ == "__main__":
    main()
