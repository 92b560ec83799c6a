#!/usr/bin/env python3
"""Every model file of a corpus that carries colours or textures, rendered by fastshade
next to f3d, as one contact sheet (docs/img/colours_vs_f3d.png; docs/PERFORMANCE.md
has nothing to do with it: the differences are listed in docs/scene-format.md,
"Materials from model files").

  /usr/bin/python3 bench/contact_sheet.py [--build build/release] [--root /usr/share/assimp/models]
      [--out docs/img/colours_vs_f3d.png] [--list /tmp/colour_files.txt]

Which files: those for which bench/scan_colours.cc (fastshade_scan_colours) reports
vertex colours, a diffuse or base-colour texture, or a material whose diffuse colour is
not grey, among the extensions `fastshade formats` lists. Each pair is fastshade's
`render FILE --size 200x150` (its defaults: 4 samples, the automatic camera) and f3d's
picture of the same size under an Xvfb server this script starts. The sheet holds the
files both render (--all: every file, a refusal shown as its first line of stderr); the
script prints every file's outcome for both. Needs matplotlib (Debian's
python3-matplotlib is for /usr/bin/python3), f3d and Xvfb."""
import argparse, os, subprocess, sys, tempfile, time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from corpus_tally import model_extensions, render, render_f3d  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default="build/release")
    ap.add_argument("--root", default="/usr/share/assimp/models")
    ap.add_argument("--out", default="docs/img/colours_vs_f3d.png")
    ap.add_argument("--list", default=None, help="also write the files and what they carry here")
    ap.add_argument("--size", default="200x150")
    ap.add_argument("--timeout", type=float, default=30)
    ap.add_argument("--columns", type=int, default=4, help="pairs a row")
    ap.add_argument("--all", action="store_true", help="also the files one of the two does not render")
    args = ap.parse_args()
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.image as mpimg
    import matplotlib.pyplot as plt

    binary = os.path.abspath(os.path.join(args.build, "fastshade"))
    scan = os.path.abspath(os.path.join(args.build, "bench", "fastshade_scan_colours"))
    exts = model_extensions(binary)
    files = sorted(os.path.join(d, n) for d, _, names in os.walk(args.root) for n in names
                   if os.path.splitext(n)[1].lower() in exts)
    carrying = []
    for path in files:  # one process a file: an importer that hangs or crashes costs only its file
        try:
            out = subprocess.run([scan, path], capture_output=True, text=True, timeout=args.timeout).stdout
        except subprocess.TimeoutExpired:
            continue
        for line in out.splitlines():
            fields = dict(f.split("=") for f in line.split()[-3:])  # the path may hold spaces
            if fields and (fields["vertex_colors"] != "0" or fields["textures"] != "0"
                           or fields["colored_materials"] != "0"):
                carrying.append((path, fields))
    if args.list:
        with open(args.list, "w") as f:
            for path, fields in carrying:
                f.write(os.path.relpath(path, args.root) + " " + " ".join(f"{k}={v}" for k, v in fields.items()) + "\n")
    env = dict(os.environ, DISPLAY=":97")
    xvfb = subprocess.Popen(["Xvfb", ":97", "-screen", "0", "1280x1024x24"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    time.sleep(1.0)
    cells = []
    try:
        with tempfile.TemporaryDirectory() as tmp:
            for i, (path, _) in enumerate(carrying):
                ours, theirs = os.path.join(tmp, f"{i}_fastshade.png"), os.path.join(tmp, f"{i}_f3d.png")
                a = render(binary, path, ours, args.size, args.timeout)
                b = render_f3d(path, theirs, args.size, args.timeout, env)
                # f3d colours its messages with terminal escapes: dropped.
                plain = lambda text: "".join(c for c in text if c.isprintable())[:60]
                load = lambda kind, png: mpimg.imread(png) if kind[0] in ("rendered", "empty") else plain(kind[1])
                name = os.path.relpath(path, args.root)
                print(f"{name}: fastshade {a[0]}, f3d {b[0]}", flush=True)
                if args.all or (a[0] == "rendered" and b[0] == "rendered"):
                    cells.append((name, load(a, ours), load(b, theirs)))
    finally:
        xvfb.terminate()
    cols = args.columns
    rows = (len(cells) + cols - 1) // cols
    fig, axes = plt.subplots(rows, 2 * cols, figsize=(2 * cols * 2.0, rows * 1.75))
    for ax in axes.flat:
        ax.axis("off")
    for k, (name, ours, theirs) in enumerate(cells):
        for j, (who, picture) in enumerate((("fastshade", ours), ("f3d", theirs))):
            ax = axes.flat[(k // cols) * 2 * cols + (k % cols) * 2 + j]
            if isinstance(picture, str):
                ax.text(0.5, 0.5, picture, ha="center", va="center", fontsize=4, wrap=True)
            else:
                ax.imshow(picture)
            ax.set_title(f"{name[-34:]}\n{who}" if j == 0 else f"\n{who}", fontsize=4.5)
    plt.tight_layout(pad=0.2)
    fig.savefig(args.out, dpi=110)
    print(f"{len(cells)} files; wrote {args.out}")


if __name__ == "__main__":
    main()
