#!/usr/bin/env python3
"""Loads every model file of the fuzz corpora and of Debian's assimp-testmodels with the
release CLI, one process per file, and prints the ten slowest (docs/ROBUSTNESS.md: no
input may take more than 1 s to load).

    python3 tests/fuzz/replay_slowest.py [--cli build/release/fastshade] [--top 10]

Corpora: the checked-in seeds (tests/fuzz/corpus/{obj,ply,stl,gltf}) and the grown ones
of timed runs (build/fuzz/fuzz-work/corpus_*) when they exist; each input is copied to a
file with its target's extension (.glb for binary glTF), as the fuzz target hands it to
LoadModel. assimp-testmodels (/usr/share/assimp/models) when installed: every file whose
extension is not an image, text or buffer. Each file is rendered at 64x48 with
--timings; the time reported is the process's wall time (a refusal costs time too), next
to the load time that --timings prints for a file that loads. A process still running
after --kill-after seconds is killed and counted as a hang.
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
ASSIMP = "/usr/share/assimp/models"
MODEL_TARGETS = {"obj": ".obj", "ply": ".ply", "stl": ".stl", "gltf": ".gltf"}
NOT_MODELS = {".png", ".jpg", ".jpeg", ".tga", ".bmp", ".dds", ".gif", ".txt", ".md", ".bin", ".mtl",
              ".glsl", ".pdf", ".html", ".h", ".c", ".cpp", ".py", ".sh", ".json"}


def corpus_inputs(tmp):
    """(label, path) for every input of the model corpora, copied under its extension."""
    dirs = []
    for target in MODEL_TARGETS:
        dirs.append((target, os.path.join(REPO, "tests", "fuzz", "corpus", target)))
        dirs.append((target, os.path.join(REPO, "build", "fuzz", "fuzz-work", "corpus_" + target)))
    seen = set()
    for target, d in dirs:
        if not os.path.isdir(d):
            continue
        for name in sorted(os.listdir(d)):
            src = os.path.join(d, name)
            with open(src, "rb") as f:
                data = f.read()
            key = (target, data)
            if key in seen:  # the grown corpus starts as a copy of the seeds
                continue
            seen.add(key)
            ext = MODEL_TARGETS[target]
            if target == "gltf" and data[:4] == b"glTF":
                ext = ".glb"
            dst = os.path.join(tmp, "%s_%d%s" % (target, len(seen), ext))
            with open(dst, "wb") as f:
                f.write(data)
            yield "%s/%s" % (os.path.relpath(d, REPO), name), dst


def assimp_inputs():
    if not os.path.isdir(ASSIMP):
        return
    for root, _, files in os.walk(ASSIMP):
        for name in sorted(files):
            if os.path.splitext(name)[1].lower() not in NOT_MODELS:
                path = os.path.join(root, name)
                yield os.path.relpath(path, os.path.dirname(ASSIMP)), path


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cli", default=os.path.join(REPO, "build", "release", "fastshade"))
    ap.add_argument("--top", type=int, default=10)
    ap.add_argument("--kill-after", type=float, default=60.0)
    args = ap.parse_args()
    if not os.access(args.cli, os.X_OK):
        sys.exit("%s: not built (cmake --build --preset release --target fastshade_cli)" % args.cli)
    results = []  # (wall s, load ms or None, exit status, label, first line of stderr)
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "out.png")
        inputs = list(corpus_inputs(tmp)) + list(assimp_inputs())
        for label, path in inputs:
            cmd = [args.cli, "render", path, "--size", "64x48", "--timings", "-o", out]
            start = time.monotonic()
            try:
                p = subprocess.run(cmd, capture_output=True, text=True, errors="replace", timeout=args.kill_after)
                status, err = p.returncode, p.stderr
            except subprocess.TimeoutExpired:
                status, err = "hang", "killed after %g s" % args.kill_after
            wall = time.monotonic() - start
            m = re.search(r"^load ([0-9.]+) ms", err, re.M)
            lines = [l for l in err.splitlines() if l.startswith("fastshade")]
            results.append((wall, float(m.group(1)) if m else None, status, label, lines[0] if lines else ""))
    results.sort(key=lambda r: r[0], reverse=True)
    loaded = sum(1 for r in results if r[2] == 0)
    crashed = [r for r in results if r[2] not in (0, 1, 2)]
    print("%d files (%d loaded and rendered, %d refused, %d crashed or hung); the %d slowest:" %
          (len(results), loaded, len(results) - loaded - len(crashed), len(crashed), args.top))
    print("%8s %9s %6s  %s" % ("wall s", "load ms", "exit", "file"))
    for wall, load, status, label, line in results[:args.top]:
        print("%8.3f %9s %6s  %s%s" % (wall, "-" if load is None else "%.1f" % load, status, label,
                                       "" if status == 0 else "  (" + line[:100] + ")"))
    for wall, load, status, label, line in crashed:
        print("CRASH/HANG %s: exit %s %s" % (label, status, line[:100]))
    return 1 if crashed else 0


if __name__ == "__main__":
    sys.exit(main())
