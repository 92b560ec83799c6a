#!/usr/bin/env python3
"""The quality-speed plot of `fastshade bench --method all`: PSNR against the first method
(phong: exact) over Mpixels/s, one point per variant, the tolerances of a method joined by
a line, images identical to the first method's drawn on a line at the top.

Its input is the JSON lines (one object per variant and thread count) of

    fastshade bench bench/models/bunny.obj --size 1920x1080 --shading phong --method all \\
        --tolerances 1,2,4,8 --json > qs.json
    python3 bench/plot_quality_speed.py qs.json -o qs.png

It plots the rows of one thread count: the largest in the file unless --threads says.
Needs matplotlib (Debian: python3-matplotlib, for /usr/bin/python3).
"""
import argparse
import json
import sys

IDENTICAL_DB = 999  # what bench prints as psnr_db for an image identical to the first method's
COLORS = ["black", "tab:gray", "tab:orange", "tab:blue", "tab:green", "tab:red", "tab:purple", "tab:brown"]


def read_rows(path):
    stream = sys.stdin if path == "-" else open(path, encoding="utf-8")
    rows = []
    with stream:
        for number, line in enumerate(stream, 1):
            if not line.strip():
                continue
            try:
                row = json.loads(line)
            except json.JSONDecodeError as e:
                sys.exit(f"{path}:{number}: not a JSON line ({e})")
            if "psnr_db" not in row:
                sys.exit(f"{path}:{number}: no psnr_db: the plot needs the output of "
                         "fastshade bench --method all --json")
            rows.append(row)
    if not rows:
        sys.exit(f"{path}: no rows")
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("json", help="output of fastshade bench --method all --json ('-': standard input)")
    ap.add_argument("-o", "--output", required=True, help="the plot (.png, or another format matplotlib writes)")
    ap.add_argument("--threads", type=int, help="the thread count to plot (default: the largest in the file)")
    ap.add_argument("--title", help="title (default: input, size, threads and SIMD target of the rows)")
    args = ap.parse_args()
    try:
        import matplotlib
    except ImportError:
        sys.exit("plot_quality_speed.py: needs matplotlib (Debian: apt-get install python3-matplotlib)")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = read_rows(args.json)
    threads = args.threads if args.threads is not None else max(r["threads"] for r in rows)
    rows = [r for r in rows if r["threads"] == threads]
    if not rows:
        sys.exit(f"{args.json}: no rows at {threads} threads")
    first = rows[0]
    title = args.title or "{} {}x{}, {} thread{}, {}".format(first["input"], first["width"], first["height"], threads,
                                                             "" if threads == 1 else "s", first["simd_target"])

    finite = [r["psnr_db"] for r in rows if r["psnr_db"] < IDENTICAL_DB]
    low, high = (min(finite), max(finite)) if finite else (0.0, 100.0)
    top = high + 0.1 * (high - low) + 1  # where "identical" is drawn

    xmax = max(r["mpixels_per_s"] for r in rows)
    fig, ax = plt.subplots(figsize=(11, 7.2), dpi=100)
    methods = list(dict.fromkeys(r["method"] for r in rows))
    labels = []  # [x, y, [levels], colour]: a tolerant variant is "method@levels"
    for m, method in enumerate(methods):
        points = [r for r in rows if r["method"] == method]
        x = [r["mpixels_per_s"] for r in points]
        y = [top if r["psnr_db"] >= IDENTICAL_DB else r["psnr_db"] for r in points]
        color = COLORS[m % len(COLORS)]
        ax.plot(x, y, "-x", color=color, markersize=10, markeredgewidth=2, linewidth=1.5, label=method)
        mine = []  # the points of a method that fall together get one label ("1,2,4,8")
        for r, px, py in zip(points, x, y):
            variant = r.get("variant", method)
            if "@" not in variant:
                continue
            near = [l for l in mine if abs(l[0] - px) < 0.015 * xmax and abs(l[1] - py) < 0.012 * (top - low)]
            if near:
                near[0][2].append(variant.split("@", 1)[1])
            else:
                mine.append([px, py, [variant.split("@", 1)[1]], color])
        labels += mine
    ax.axhline(top, color="0.6", linestyle=":", linewidth=1)
    ax.annotate("identical to {}".format(methods[0]), (0, top), textcoords="offset points", xytext=(4, 4),
                fontsize=9, color="0.35")
    ax.set_xlim(0, 1.1 * xmax)
    ax.set_ylim(low - 2 - 0.05 * (high - low), top + 0.06 * (top - low) + 1)
    ax.set_xlabel("Mpixels/s (median frame)")
    ax.set_ylabel("PSNR against {} (dB)".format(methods[0]))
    ax.set_title(title)
    ax.grid(True, color="0.9")
    legend = ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1), title="method", frameon=True)
    if labels:
        ax.text(1.02, 0.02, "numbers: tolerance\nin 8-bit levels", transform=ax.transAxes, fontsize=9,
                color="0.35", va="bottom")
    fig.tight_layout()
    place_labels(ax, labels, [(r["mpixels_per_s"], top if r["psnr_db"] >= IDENTICAL_DB else r["psnr_db"])
                              for r in rows])
    fig.savefig(args.output, bbox_extra_artists=[legend])


def place_labels(ax, labels, markers):
    """Each label beside its point on the first side where it covers no other label and no
    marker (the lines of a method run down to the right: up-right and down-left first)."""
    to_points = 72 / ax.figure.dpi
    def at(x, y):
        px, py = ax.transData.transform((x, y))
        return px * to_points, py * to_points
    taken = [(mx - 6, my - 6, mx + 6, my + 6) for mx, my in (at(x, y) for x, y in markers)]
    sides = [(7, 3, "left"), (-7, -12, "right"), (7, -12, "left"), (-7, 3, "right")]
    for x, y, levels, color in labels:
        text = ",".join(levels)
        px, py = at(x, y)
        width, height = 4.8 * len(text), 8
        def box(side):
            dx, dy, align = side
            left = px + dx if align == "left" else px + dx - width
            return (left, py + dy, left + width, py + dy + height)
        def free(b):
            return all(b[2] <= t[0] or b[0] >= t[2] or b[3] <= t[1] or b[1] >= t[3] for t in taken
                       if t != (px - 6, py - 6, px + 6, py + 6))
        side = next((s for s in sides if free(box(s))), sides[0])
        taken.append(box(side))
        ax.annotate(text, (x, y), textcoords="offset points", xytext=side[:2], ha=side[2], fontsize=8, color=color)

if __name__ == "__main__":
    main()
