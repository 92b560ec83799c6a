#!/usr/bin/env python3
"""What a call from Python costs on top of the library's frame.

Loads MODEL once, then times, in alternating blocks:
  library   `fastshade bench MODEL --size WxH --samples S --threads T --json`: the library's
            frame (Render of the loaded scene), median over its frames
  python    fastshade.Renderer(...).render(mesh): the Python call with everything it adds
            (the scene from the mesh, the settings, the frame, the numpy array), median
and prints both medians and their difference. Run with Debian's python3 and the built
package on PYTHONPATH:

  PYTHONPATH=build/release/python /usr/bin/python3 bench/python_overhead.py \\
      /usr/share/assimp/models/OBJ/WusonOBJ.obj --binary build/release/fastshade
"""
import argparse
import json
import statistics
import subprocess
import sys
import time

import fastshade


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("model")
    ap.add_argument("--binary", default="build/release/fastshade")
    ap.add_argument("--size", default="320x240")
    ap.add_argument("--samples", type=int, default=4)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--frames", type=int, default=50)
    ap.add_argument("--blocks", type=int, default=5)
    args = ap.parse_args()
    w, h = (int(v) for v in args.size.lower().split("x"))

    mesh = fastshade.load(args.model)
    r = fastshade.Renderer(size=(w, h), samples=args.samples, threads=args.threads)
    for _ in range(5):
        r.render(mesh)
    lib, py = [], []
    for _ in range(args.blocks):
        out = subprocess.run([args.binary, "bench", args.model, "--size", args.size, "--samples", str(args.samples),
                              "--threads", str(args.threads), "--frames", str(args.frames), "--json"],
                             check=True, capture_output=True, text=True).stdout
        lib.append(json.loads(out.splitlines()[0])["median_ms"])
        times = []
        for _ in range(args.frames):
            t = time.perf_counter()
            r.render(mesh)
            times.append((time.perf_counter() - t) * 1000)
        py.append(statistics.median(times))
    lib_ms, py_ms = statistics.median(lib), statistics.median(py)
    print(f"{args.model}: {args.size}, {args.samples} samples, {args.threads} threads, SIMD {fastshade.simd_target()}; "
          f"medians of {args.blocks} alternating blocks of {args.frames} frames")
    print(f"library frame {lib_ms:.3f} ms, Python call {py_ms:.3f} ms: +{py_ms - lib_ms:.3f} ms "
          f"({100 * (py_ms / lib_ms - 1):+.1f}%)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
