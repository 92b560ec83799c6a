#!/usr/bin/env python3
"""Thumbnails per second of fastshade.batch.render_all on a Dask LocalCluster of 2 worker
processes, against one `fastshade render` process per file and f3d per file.

The models: the N smallest files under ROOT (default: Debian's assimp-testmodels) that
`fastshade batch` renders. Each tool renders them at SIZE, two at a time, in alternating
rounds; f3d only the ones it renders too (a --write-list of bench/corpus_tally.py
--renderer f3d). The cluster is started once, before the rounds, and its start is printed
apart.

  python3 bench/corpus_tally.py --renderer f3d --size 256x256 --write-list /tmp/f3d256.tsv
  PYTHONPATH=build/release/python /usr/bin/python3 bench/python_batch_throughput.py \\
      --f3d-list /tmp/f3d256.tsv --count 200 --rounds 2
"""
import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

import fastshade.batch
from dask.distributed import Client, LocalCluster

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from batch_throughput import f3d_rendered, files_batch_renders, run_each  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--binary", default="build/release/fastshade")
    ap.add_argument("--root", default="/usr/share/assimp/models")
    ap.add_argument("--size", default="256x256")
    ap.add_argument("--count", type=int, default=200)
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--f3d-list")
    args = ap.parse_args()
    w, h = (int(v) for v in args.size.lower().split("x"))
    work = tempfile.mkdtemp(prefix="fastshade-pybatch-")
    ok, _ = files_batch_renders(args.binary, args.root, args.size, work)
    files = sorted(sorted(ok, key=os.path.getsize)[:args.count])
    print(f"{len(files)} smallest of the {len(ok)} files fastshade renders under {args.root} "
          f"(largest {max(os.path.getsize(f) for f in files) / 1024:.0f} KB)")
    f3d_files = []
    if args.f3d_list:
        rendered = f3d_rendered(args.f3d_list, args.root)
        f3d_files = [f for f in files if f in rendered]
        print(f"{len(f3d_files)} of them render with f3d too")

    t = time.perf_counter()
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                           dashboard_address=None)
    client = Client(cluster)
    client.run(lambda: __import__("fastshade"))
    print(f"LocalCluster of 2 worker processes started in {time.perf_counter() - t:.2f} s (not in the figures)")
    xvfb, env = None, None
    if f3d_files:
        env = dict(os.environ, DISPLAY=":98")
        xvfb = subprocess.Popen(["Xvfb", ":98", "-screen", "0", "1280x1024x24"], stdout=subprocess.DEVNULL,
                                stderr=subprocess.DEVNULL)
        time.sleep(1.0)
    times = {"render_all": [], "render per file": [], "f3d per file": []}
    try:
        for r in range(args.rounds):
            out = os.path.join(work, f"dask-{r}")
            t = time.perf_counter()
            entries = fastshade.batch.render_all(files, out, size=(w, h), client=client)
            times["render_all"].append(time.perf_counter() - t)
            assert all(e["status"] == "ok" for e in entries), [e for e in entries if e["status"] != "ok"][:3]
            shutil.rmtree(out)
            cmds = [[args.binary, "render", f, "-o", os.path.join(work, f"r-{i}.png"), "--size", args.size]
                    for i, f in enumerate(files)]
            times["render per file"].append(run_each(cmds, 2))
            if f3d_files:
                cmds = [["f3d", f, "--output", os.path.join(work, f"f-{i}.png"), "--resolution", f"{w},{h}"]
                        for i, f in enumerate(f3d_files)]
                times["f3d per file"].append(run_each(cmds, 2, env))
    finally:
        client.close()
        cluster.close()
        if xvfb:
            xvfb.terminate()
        shutil.rmtree(work, ignore_errors=True)
    print(f"\n{args.size}, two at a time, median of {args.rounds} rounds\n")
    print("| tool | files | seconds | files/s |")
    print("|---|---:|---:|---:|")
    for tool, t in times.items():
        if not t:
            continue
        n = len(f3d_files) if tool.startswith("f3d") else len(files)
        m = statistics.median(t)
        print(f"| {tool} | {n} | {m:.2f} | {n / m:.1f} |")


if __name__ == "__main__":
    sys.exit(main())
