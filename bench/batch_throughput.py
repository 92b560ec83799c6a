#!/usr/bin/env python3
"""Files per second over a corpus: `fastshade batch` against one process per file.

Over the model files of ROOT (default: Debian's assimp-testmodels) that `fastshade batch`
renders, at SIZE (default 256x256), in alternating rounds:
  batch      fastshade batch --from-list LIST --jobs JOBS (one process, forked workers)
  thumbnail  fastshade thumbnail -s N FILE OUT, one process per file, JOBS at a time
  f3d        f3d FILE --output OUT --resolution W,H per file, JOBS at a time, under one Xvfb
             server this script starts; only over the files f3d renders too (--f3d-list, a
             `bench/corpus_tally.py --renderer f3d --write-list` file), since a refusal is
             not a picture
and prints the median files/s of each, over the whole list and over the files both render.

  python3 bench/corpus_tally.py --renderer f3d --size 256x256 --write-list /tmp/f3d.tsv
  python3 bench/batch_throughput.py --f3d-list /tmp/f3d.tsv --rounds 3
"""
import argparse
import concurrent.futures
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time


def run_batch(binary, listfile, out, size, jobs, report=None):
    cmd = [binary, "batch", "--from-list", listfile, "-o", out, "--size", size, "--jobs", str(jobs)]
    if report:
        cmd += ["--report", report]
    t = time.perf_counter()
    subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - t


def files_batch_renders(binary, root, size, work):
    """(the files `fastshade batch -r ROOT` renders, sorted; how many model files it saw),
    from one run's report."""
    report = os.path.join(work, "probe.jsonl")
    subprocess.run([binary, "batch", "-r", root, "-o", os.path.join(work, "probe"), "--size", size,
                    "--report", report, "--timeout", "30"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    lines = [json.loads(l) for l in open(report)]
    return sorted(l["file"] for l in lines if l["status"] == "ok"), len(lines)


def f3d_rendered(f3d_list, root):
    """The files a `bench/corpus_tally.py --renderer f3d --write-list` file says f3d rendered."""
    return {os.path.join(root, l.split("\t", 1)[1].strip()) for l in open(f3d_list) if l.startswith("rendered\t")}


def run_each(cmds, jobs, env=None):
    """Seconds to run every command, `jobs` at a time."""
    def one(cmd):
        subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env, timeout=120)

    t = time.perf_counter()
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        list(pool.map(one, cmds))
    return time.perf_counter() - t


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--binary", default="build/release/fastshade")
    ap.add_argument("--root", default="/usr/share/assimp/models")
    ap.add_argument("--size", default="256x256")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--f3d-list", help="corpus_tally.py --renderer f3d --write-list output")
    args = ap.parse_args()
    side = args.size.lower().split("x")[0]

    work = tempfile.mkdtemp(prefix="fastshade-batch-bench-")
    files, seen = files_batch_renders(args.binary, args.root, args.size, work)
    print(f"{len(files)} of {seen} model files under {args.root} render with fastshade batch")
    both = files
    if args.f3d_list:
        f3d_ok = f3d_rendered(args.f3d_list, args.root)
        both = [f for f in files if f in f3d_ok]
        print(f"{len(both)} of them render with f3d too")

    sets = {"all": files, "both": both}
    lists = {}
    for name, fs in sets.items():
        lists[name] = os.path.join(work, f"{name}.txt")
        with open(lists[name], "w") as f:
            f.write("\n".join(fs) + "\n")

    xvfb, env = None, None
    if args.f3d_list:
        env = dict(os.environ, DISPLAY=":97")
        xvfb = subprocess.Popen(["Xvfb", ":97", "-screen", "0", "1280x1024x24"], stdout=subprocess.DEVNULL,
                                stderr=subprocess.DEVNULL)
        time.sleep(1.0)
    times = {}
    try:
        for r in range(args.rounds):
            for setname, fs in sets.items():
                out = os.path.join(work, f"out-{r}-{setname}")
                times.setdefault(("batch", setname), []).append(
                    run_batch(args.binary, lists[setname], out, args.size, args.jobs))
                cmds = [[args.binary, "thumbnail", "-s", side, f, os.path.join(work, f"t-{i}.png")]
                        for i, f in enumerate(fs)]
                times.setdefault(("thumbnail", setname), []).append(run_each(cmds, args.jobs))
                if args.f3d_list and setname == "both":
                    w, h = args.size.lower().split("x")
                    cmds = [["f3d", f, "--output", os.path.join(work, f"f-{i}.png"), "--resolution", f"{w},{h}"]
                            for i, f in enumerate(fs)]
                    times.setdefault(("f3d", setname), []).append(run_each(cmds, args.jobs, env))
    finally:
        if xvfb:
            xvfb.terminate()
    print(f"\n{args.size}, {args.jobs} at a time, median of {args.rounds} rounds (files/s; seconds in brackets)\n")
    print("| files | batch | thumbnail per file | f3d per file |")
    print("|---|---:|---:|---:|")
    for setname, fs in sets.items():
        cells = []
        for tool in ("batch", "thumbnail", "f3d"):
            t = times.get((tool, setname))
            cells.append(f"{len(fs) / statistics.median(t):.1f} ({statistics.median(t):.2f} s)" if t else "")
        print(f"| {setname} ({len(fs)}) | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    sys.exit(main())
