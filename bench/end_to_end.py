#!/usr/bin/env python3
"""The speed issue's end-to-end job and the foundation issue's load-vs-render figure.

Whole processes of `fastshade render MODEL -o out.png --size 800x600` (start, load,
render, encode, exit), timed by hyperfine (-N, warm-up runs first), for the 3.7k-triangle
bunny OBJ and UV spheres as binary STL of 100k and 1M triangles, with facet normals and
with zero normals (computed smooth normals): median and min ms per process against the
10x-f3d targets (57, 77 and 200 ms). Then, for each model, alternating runs of
`--timings` give the median load, render and encode times (and for the 1M STLs the same
at 1280x720, the default size: the load-vs-render figure) and /usr/bin/time the peak RSS.

    python3 bench/end_to_end.py --build build/release [--runs 15] [--out /tmp/fastshade_e2e]

Needs hyperfine (Debian package) and the models it writes with bench/make_stl.py.
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
TARGETS = {"bunny": 57, "100k": 77, "1m": 200}


def models(out):
    made = [("bunny.obj", os.path.join(HERE, "models", "bunny.obj"), "bunny")]
    for rings, segments, tag in ((224, 224, "100k"), (501, 1000, "1m")):
        for mode in ("normals", "zero"):
            path = os.path.join(out, f"sphere{tag}_{mode}.stl")
            if not os.path.exists(path):
                subprocess.run([sys.executable, os.path.join(HERE, "make_stl.py"), str(rings), str(segments), path, mode],
                               check=True, stdout=subprocess.DEVNULL)
            made.append((f"sphere{tag}_{mode}.stl", path, tag))
    return made


def timings(exe, path, image, size, samples):
    err = subprocess.run([exe, "render", path, "-o", image, "--size", size, "--samples", str(samples), "--timings"],
                         check=True,
                         capture_output=True, text=True).stderr
    m = re.search(r"load ([\d.]+) ms, render ([\d.]+) ms .*encode ([\d.]+) ms", err)
    return tuple(float(x) for x in m.groups())


def peak_mib(exe, path, image, size, samples):
    err = subprocess.run(["/usr/bin/time", "-f", "%M", exe, "render", path, "-o", image, "--size", size,
                          "--samples", str(samples)],
                         check=True, capture_output=True, text=True).stderr
    return int(err.strip().splitlines()[-1]) / 1024


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build/release")
    ap.add_argument("--runs", type=int, default=15)
    ap.add_argument("--out", default="/tmp/fastshade_e2e")
    # One sample, as f3d draws by default (its anti-aliasing is off unless asked for), and as
    # the targets were set; render's own default is 4 (docs/PERFORMANCE.md).
    ap.add_argument("--samples", type=int, default=1)
    args = ap.parse_args()
    exe = os.path.abspath(os.path.join(args.build, "fastshade"))
    os.makedirs(args.out, exist_ok=True)
    image = os.path.join(args.out, "out.png")
    rows = []
    todo = models(args.out)
    for name, path, tag in todo:
        js = os.path.join(args.out, "hyperfine.json")
        subprocess.run(["hyperfine", "-N", "-w", "3", "-r", str(args.runs), "--export-json", js,
                        f"{exe} render {path} -o {image} --size 800x600 --samples {args.samples}"], check=True, stdout=subprocess.DEVNULL)
        r = json.load(open(js))["results"][0]
        rows.append((name, tag, r["median"] * 1000, r["min"] * 1000))
    print("| model | 10x-f3d target ms | whole process median ms | min ms | load / render / encode ms | peak MiB |")
    print("|---|---:|---:|---:|---:|---:|")
    for (name, tag, median, low), (_, path, _) in zip(rows, todo):
        stages = [timings(exe, path, image, "800x600", args.samples) for _ in range(max(5, args.runs // 3))]
        load, render, encode = (statistics.median(s[i] for s in stages) for i in range(3))
        print(f"| {name} | {TARGETS[tag]} | {median:.1f} | {low:.1f} | {load:.1f} / {render:.1f} / {encode:.1f} | "
              f"{peak_mib(exe, path, image, '800x600', args.samples):.1f} |")
    print()
    print("Load against render, 1M-triangle STLs, 1280x720 (the default size), "
          f"{args.runs} alternating runs, medians:")
    print()
    print("| model | load ms | render ms | load <= render in |")
    print("|---|---:|---:|---:|")
    big = [(name, path) for name, path, tag in todo if tag == "1m"]
    runs = {name: [] for name, _ in big}
    for _ in range(args.runs):
        for name, path in big:
            runs[name].append(timings(exe, path, image, "1280x720", args.samples))
    for name, _ in big:
        load = statistics.median(r[0] for r in runs[name])
        render = statistics.median(r[1] for r in runs[name])
        wins = sum(r[0] <= r[1] for r in runs[name])
        print(f"| {name} | {load:.1f} | {render:.1f} | {wins} of {args.runs} runs |")


if __name__ == "__main__":
    main()
