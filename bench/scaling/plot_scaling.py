#!/usr/bin/env python3
"""Draws bench/scaling's chart from its CSV: ms per frame against work, log-log.

    python3 bench/scaling/plot_scaling.py CSV [OUT.png]

CSV is scaling.csv (width,height,pixels,stacks,slices,triangles,vertices,renderer,threads,round,
ms_median,...); OUT (default: scaling.png beside the CSV) gets two panels: left, ms against
triangles at 1920x1080; right, ms against pixels at the 100k-triangle tessellation. Each point is
its best round's median. Colour: smash blue, llvmpipe red; marker: circle 1 thread, square 2;
each segment is labelled with its log-log slope (1: cost proportional to the work); the dotted
grey lines have slope 1. Needs Debian's python3-matplotlib.
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402

COLOURS = {"smash": "#285adc", "llvmpipe": "#dc2828"}
MARKERS = "osD^"


def fail(message):
    print(f"plot_scaling: {message}", file=sys.stderr)
    sys.exit(2)


def best_rows(path):
    best = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            try:
                r = {k: int(row[k]) for k in ("width", "height", "pixels", "triangles", "threads")}
                r["renderer"] = row["renderer"]
                r["ms"] = float(row["ms_median"])
            except (KeyError, ValueError) as e:
                fail(f"{path}: not a scaling CSV ({e})")
            key = (r["width"], r["height"], r["triangles"], r["renderer"], r["threads"])
            if key not in best or r["ms"] < best[key]["ms"]:
                best[key] = r
    return list(best.values())


def panel(ax, rows, x_key, x_label, title):
    for renderer in ("smash", "llvmpipe"):
        for threads in sorted({r["threads"] for r in rows}):
            pts = sorted((r[x_key], r["ms"]) for r in rows if r["renderer"] == renderer and r["threads"] == threads)
            if not pts:
                continue
            xs, ys = zip(*pts)
            ax.plot(xs, ys, color=COLOURS.get(renderer, "grey"), marker=MARKERS[(threads - 1) % 4],
                    linestyle="-" if threads == 1 else "--", label=f"{renderer} {threads}T")
            for (x0, y0), (x1, y1) in zip(pts, pts[1:]):
                slope = math.log(y1 / y0) / math.log(x1 / x0)
                ax.annotate(f"{slope:.2f}", (math.sqrt(x0 * x1), math.sqrt(y0 * y1)), xytext=(0, 5 if threads == 1 else -12),
                            textcoords="offset points", fontsize=8, color=COLOURS.get(renderer, "grey"), ha="center")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.autoscale_view()
    lo, hi = ax.get_xlim()
    ylo, yhi = ax.get_ylim()
    decades = math.log10(hi / lo)
    for k in range(math.floor(math.log10(ylo) - decades), math.ceil(math.log10(yhi)) + 1):  # slope-1 guides
        y0 = 10.0 ** k
        ax.plot([lo, hi], [y0, y0 * hi / lo], color="#c8c8c8", linestyle=":", linewidth=0.8, zorder=0)
    ax.set_xlim(lo, hi)
    ax.set_ylim(ylo, yhi)
    ax.set_xlabel(x_label)
    ax.set_ylabel("ms per frame (median, best round)")
    ax.set_title(title)
    ax.grid(True, which="major", color="#e1e1e1")
    ax.legend(fontsize=8)


def main():
    if len(sys.argv) not in (2, 3):
        fail("usage: plot_scaling.py CSV [OUT.png]")
    path = sys.argv[1]
    if not os.path.isfile(path):
        fail(f"{path}: no such file")
    out = sys.argv[2] if len(sys.argv) == 3 else os.path.join(os.path.dirname(path) or ".", "scaling.png")
    rows = best_rows(path)
    by_triangles = [r for r in rows if (r["width"], r["height"]) == (1920, 1080)]
    # The resolution sweep: the tessellation whose triangle count is nearest 100k.
    near = min({r["triangles"] for r in rows}, key=lambda n: abs(math.log(n / 100000)), default=None)
    by_pixels = [r for r in rows if r["triangles"] == near]
    if not by_triangles and not by_pixels:
        fail(f"{path}: no 1920x1080 points and no 100k-triangle points")
    fig, (left, right) = plt.subplots(1, 2, figsize=(12, 5), dpi=110, layout="constrained")
    panel(left, by_triangles, "triangles", "triangles (1920x1080)", "cost against triangles")
    panel(right, by_pixels, "pixels", f"pixels ({near} triangles)", "cost against pixels")
    fig.suptitle("bench/scaling: the phong sphere, smash vs llvmpipe")
    fig.savefig(out)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
