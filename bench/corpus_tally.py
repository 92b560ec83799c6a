#!/usr/bin/env python3
"""Renders every model file of a corpus with `fastshade render` and prints the tally.

Walks ROOT (default: /usr/share/assimp/models, Debian's assimp-testmodels), renders each
file whose extension fastshade takes at a small size with a per-file timeout, and counts
per extension: rendered, empty (rendered, but the warning says nothing was visible),
refused (exit 1 with an error line), crashed (a signal or any other exit status) and
timed out. Which extensions are model files comes from `fastshade formats` of
--formats-from (default: the binary under test), so that a binary from before that
subcommand can be tallied over the same files.

  python3 bench/corpus_tally.py                       # build/release/fastshade
  python3 bench/corpus_tally.py --binary /work/main/build/release/fastshade \\
      --formats-from build/release/fastshade --out /tmp/pictures --details

The peer over the same files (f3d under an Xvfb server this script starts; a file counts as
rendered when f3d exits 0 and wrote a picture that is not all one colour, which needs
matplotlib to tell), then fastshade against that list:
  python3 bench/corpus_tally.py --renderer f3d --also-ext .wrl --write-list /tmp/f3d.tsv
  python3 bench/corpus_tally.py --also-ext .wrl --against /tmp/f3d.tsv --details
"""
import argparse
import collections
import concurrent.futures
import os
import signal
import subprocess
import sys
import tempfile

KINDS = ["rendered", "empty", "refused", "crashed", "timed out"]


def model_extensions(binary):
    out = subprocess.run([binary, "formats"], capture_output=True, text=True, timeout=30)
    if out.returncode != 0:
        sys.exit(f"corpus_tally: {binary} formats failed (exit {out.returncode}): "
                 f"{out.stderr.strip()} (use --formats-from with a newer binary)")
    exts = set()
    for line in out.stdout.splitlines():
        parts = line.split()
        if parts and parts[0].startswith("."):
            exts.add(parts[0].lower())
    return exts


def run(cmd, timeout, env=None):
    """(exit status, stderr), or (None, "") when it ran past `timeout` seconds. In a process
    group of its own, so that a timeout kills the renderer and nothing else."""
    try:
        proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                                errors="replace", start_new_session=True, env=env)
    except OSError as e:
        sys.exit(f"corpus_tally: cannot run {cmd[0]}: {e}")
    try:
        _, err = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.communicate()
        return None, ""
    return proc.returncode, err


def render(binary, path, png, size, timeout):
    """(kind, first line of stderr)."""
    cmd = [binary, "render", path, "-o", png, "--size", size, "--threads", "1"]
    returncode, err = run(cmd, timeout)
    if returncode is None:
        return "timed out", f"no answer in {timeout} s"
    lines = [l for l in err.splitlines() if l.strip()]
    line = lines[0] if lines else ""
    if returncode == 0:
        return ("empty" if "nothing visible" in err else "rendered"), line
    # A library inside assimp may print a line of its own first (openddl-parser does).
    errors = [l for l in lines if l.startswith("fastshade: error:")]
    if returncode == 1 and errors:
        extra = f" (after {len(lines) - 1} other line(s) on stderr)" if len(lines) > 1 else ""
        return "refused", errors[0] + extra
    return "crashed", f"exit {returncode}: {line}"


def uniform_picture(png):
    """True when every pixel of the PNG has one colour (f3d exits 0 with an empty picture
    where it read nothing); False too when matplotlib is missing to tell."""
    try:
        import matplotlib.image
    except ImportError:
        return False
    pixels = matplotlib.image.imread(png)
    return bool((pixels == pixels[0, 0]).all())


def render_f3d(path, png, size, timeout, env):
    """(kind, first line of stderr) for f3d: rendered only when it wrote the picture."""
    w, h = size.lower().split("x")
    cmd = ["f3d", path, "--output", png, "--resolution", f"{w},{h}"]
    returncode, err = run(cmd, timeout, env)
    if returncode is None:
        return "timed out", f"no answer in {timeout} s"
    lines = [l for l in err.splitlines() if l.strip()]
    line = lines[0] if lines else ""
    if returncode < 0:
        return "crashed", f"signal {-returncode}: {line}"
    if returncode == 0 and os.path.exists(png) and os.path.getsize(png) > 0:
        return ("empty" if uniform_picture(png) else "rendered"), line
    return "refused", f"exit {returncode}: {line}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--binary", default="build/release/fastshade")
    ap.add_argument("--formats-from", help="binary whose `formats` lists the model extensions")
    ap.add_argument("--root", default="/usr/share/assimp/models")
    ap.add_argument("--size", default="160x120")
    ap.add_argument("--timeout", type=float, default=20.0, help="seconds per file")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", help="folder for the pictures (default: a temporary one)")
    ap.add_argument("--details", action="store_true", help="one line per file that was not rendered")
    ap.add_argument("--renderer", choices=["fastshade", "f3d"], default="fastshade")
    ap.add_argument("--also-ext", action="append", default=[], help="another extension to walk (e.g. .wrl)")
    ap.add_argument("--write-list", help="write 'KIND<TAB>FILE' for every file")
    ap.add_argument("--against", help="a --write-list of the peer: list the files it rendered and this run did not")
    args = ap.parse_args()

    exts = model_extensions(args.formats_from or args.binary) | {e.lower() for e in args.also_ext}
    env = None
    xvfb = None
    if args.renderer == "f3d":
        env = dict(os.environ, DISPLAY=":96")
        xvfb = subprocess.Popen(["Xvfb", ":96", "-screen", "0", "1280x1024x24"],
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        import time
        time.sleep(1.0)
    files = []
    for dirpath, _, names in os.walk(args.root):
        for name in sorted(names):
            ext = os.path.splitext(name)[1].lower()
            if ext in exts:
                files.append(os.path.join(dirpath, name))
    files.sort()

    tmp = None
    out = args.out
    if out is None:
        tmp = tempfile.TemporaryDirectory()
        out = tmp.name
    os.makedirs(out, exist_ok=True)

    def job(path):
        rel = os.path.relpath(path, args.root)
        png = os.path.join(out, rel.replace(os.sep, "__") + ".png")
        if args.renderer == "f3d":
            return path, rel, render_f3d(path, png, args.size, args.timeout, env)
        return path, rel, render(args.binary, path, png, args.size, args.timeout)

    tally = collections.defaultdict(collections.Counter)
    notes = []
    kinds = {}
    try:
        with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
            for path, rel, (kind, line) in pool.map(job, files):
                ext = os.path.splitext(path)[1].lower()
                tally[ext][kind] += 1
                kinds[rel] = (kind, line)
                if kind != "rendered":
                    notes.append(f"{kind:9}  {rel}: {line}")
    finally:
        if xvfb:
            xvfb.terminate()
    if args.write_list:
        with open(args.write_list, "w") as f:
            for rel in sorted(kinds):
                f.write(f"{kinds[rel][0]}\t{rel}\n")

    width = max([len(e) for e in tally] + [5])
    header = f"{'ext':<{width}}  {'files':>5}  " + "  ".join(f"{k:>9}" for k in KINDS)
    print(header)
    print("-" * len(header))
    total = collections.Counter()
    for ext in sorted(tally, key=lambda e: (-sum(tally[e].values()), e)):
        c = tally[ext]
        total.update(c)
        print(f"{ext:<{width}}  {sum(c.values()):>5}  " + "  ".join(f"{c[k]:>9}" for k in KINDS))
    print("-" * len(header))
    print(f"{'all':<{width}}  {sum(total.values()):>5}  " + "  ".join(f"{total[k]:>9}" for k in KINDS))
    if args.details:
        print()
        for n in sorted(notes):
            print(n)
    if args.against:
        peer = {}
        with open(args.against) as f:
            for row in f:
                kind, rel = row.rstrip("\n").split("\t", 1)
                peer[rel] = kind
        missed = [rel for rel, kind in sorted(peer.items()) if kind == "rendered" and kinds.get(rel, ("absent",))[0] != "rendered"]
        print(f"\n{sum(k == 'rendered' for k in peer.values())} files rendered by the peer; "
              f"{len(missed)} of them not rendered here:")
        for rel in missed:
            kind, line = kinds.get(rel, ("absent", "not walked"))
            print(f"  {kind:9}  {rel}: {line}")
    if args.out:
        print(f"\npictures in {args.out}")
    return 1 if total["crashed"] or total["timed out"] else 0


if __name__ == "__main__":
    sys.exit(main())
