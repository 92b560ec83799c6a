#!/usr/bin/env python3
"""The plots of the specular power evaluators (docs/SPECULAR.md): their curves against the
angle gamma at one exponent n, their error against gamma with the +-tolerance band, and
the max abs error against n (log-log) for fixed parameters.

Its input is the CSV of `fastshade brdf --samples` (columns panel, evaluator, param, n,
tolerance, gamma_deg, value):

    fastshade brdf --samples --n 64 > samples.csv
    python3 bench/plot_brdf.py samples.csv -o docs/img/specular_n64.png

Needs matplotlib (Debian: python3-matplotlib, for /usr/bin/python3).
"""
import argparse
import csv
import sys

MIN_ERROR = 1e-7  # where an exact form's max error (0 at its dips) is drawn on the log axis


def color_of(evaluator, param):
    """One colour per evaluator (and parameter range), the same in every panel."""
    k = int(param) if param else 0
    return {
        "exact": "black",
        "cosk": "#d91a1a" if k == 1 else "#f28c0d",
        "schlick": "#1a73e6",
        "schlick-k": "#4dbff2" if k <= 2 else "#0d9999",
        "poly2": "#9933cc",
        "poly3": "#1a9926",
        "lyon": "#8c661a" if k <= 4 else "#e64da6",
    }.get(evaluator, "tab:gray")


def label_of(evaluator, param):
    if not param:
        return evaluator
    return "{} {}={}".format(evaluator, "j" if evaluator == "lyon" else "k", param)


def read_series(path):
    """{panel: {(evaluator, param): ([x], [y])}} in the order of the file, and n and tolerance."""
    stream = sys.stdin if path == "-" else open(path, newline="", encoding="utf-8")
    panels = {"curve": {}, "max_error": {}}
    n = tolerance = None
    with stream:
        reader = csv.DictReader(stream)
        need = {"panel", "evaluator", "param", "n", "tolerance", "gamma_deg", "value"}
        if not reader.fieldnames or not need <= set(reader.fieldnames):
            sys.exit(f"{path}: not the output of fastshade brdf --samples (columns {', '.join(sorted(need))})")
        for row in reader:
            series = panels[row["panel"]].setdefault((row["evaluator"], row["param"]), ([], []))
            if row["panel"] == "curve":
                n = float(row["n"])
                series[0].append(float(row["gamma_deg"]))
            else:
                series[0].append(float(row["n"]))
            series[1].append(float(row["value"]))
            tolerance = float(row["tolerance"])
    if not panels["curve"] or ("exact", "") not in panels["curve"]:
        sys.exit(f"{path}: no curves")
    return panels, n, tolerance


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv", help="output of fastshade brdf --samples ('-': standard input)")
    ap.add_argument("-o", "--output", required=True, help="the plot (.png, or another format matplotlib writes)")
    args = ap.parse_args()
    try:
        import matplotlib
    except ImportError:
        sys.exit("plot_brdf.py: needs matplotlib (Debian: apt-get install python3-matplotlib)")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    panels, n, tolerance = read_series(args.csv)
    curves = panels["curve"]
    gamma, exact = curves[("exact", "")]
    fig, (a, b, c) = plt.subplots(3, 1, figsize=(14.2, 16.6), dpi=100)
    legend_at = dict(loc="upper left", bbox_to_anchor=(1.01, 1))

    for (evaluator, param), (x, y) in curves.items():
        # exact first and wider: an approximation on top of it stays visible.
        a.plot(x, y, color=color_of(evaluator, param), linewidth=3.2 if evaluator == "exact" else 1.6,
               label=label_of(evaluator, param))
        if evaluator != "exact":
            b.plot(x, [v - e for v, e in zip(y, exact)], color=color_of(evaluator, param), linewidth=1.6,
                   label=label_of(evaluator, param))
    a.set_title(f"cos\u207f(\u03b3) and the approximations, n = {n:g}")
    a.set_ylabel("specular power")
    a.set_ylim(-0.02, 1.02)
    b.axhline(tolerance, color="black", linestyle="--", linewidth=1, label="\u00b1tolerance")
    b.axhline(-tolerance, color="black", linestyle="--", linewidth=1)
    b.axhline(0, color="0.5", linewidth=0.8)
    b.set_title(f"error (approximation \u2212 exact) against \u03b3, n = {n:g}, tolerance {tolerance:.4g}")
    b.set_ylabel("error")
    for ax in (a, b):
        ax.set_xlim(0, gamma[-1])
        ax.set_xlabel("\u03b3 (degrees)")

    for (evaluator, param), (x, y) in panels["max_error"].items():
        c.loglog(x, [max(v, MIN_ERROR) for v in y], color=color_of(evaluator, param), linewidth=1.6,
                 label=label_of(evaluator, param))
    c.axhline(tolerance, color="black", linestyle="--", linewidth=1, label="tolerance")
    c.set_xlim(1, 1000)
    c.set_ylim(1e-6, 1)
    c.set_title("max abs error over \u03b3 in [0, 90] against n (dips: n where a form is exact)")
    c.set_xlabel("n")
    c.set_ylabel("max abs error")

    for ax in (a, b, c):
        ax.grid(True, which="major", color="0.88")
        ax.legend(**legend_at)
    fig.tight_layout()
    fig.savefig(args.output)


if __name__ == "__main__":
    main()
