#!/usr/bin/env python3
"""Draws time_vs_error's charts from its CSV: one PNG per scene, frame time against RMSE.

    python3 bench/peer/plot_time_vs_error.py CSV [OUT_DIR]

CSV is time_vs_error.csv (scene,renderer,tier,threads,ms,rmse,max_abs,psnr); OUT_DIR (default:
the CSV's folder) gets time_vs_error_<scene>.png. x: median frame ms; y: RMSE against the
double-precision reference, log scale. Colour: smash accurate (A) blue, smash fast (F) orange,
llvmpipe (LP) red, SwiftShader (SS) green, lavapipe (LV) purple; marker: circle 1 thread, square
2, triangle 3, diamond 4; dashed grey: the
Pareto front (no other point both faster and at most as wrong); dashed blue: the accurate tier's
1e-5 target. Needs Debian's python3-matplotlib.
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

COLOURS = {"accurate": "#285adc", "fast": "#f09614", "llvmpipe": "#dc2828", "swiftshader": "#1e9646",
           "lavapipe": "#8c3cb4"}
# Legend names and point labels, in the legend's order.
NAMES = {"accurate": ("smash accurate", "A"), "fast": ("smash fast", "F"), "llvmpipe": ("llvmpipe", "LP"),
         "swiftshader": ("SwiftShader", "SS"), "lavapipe": ("lavapipe", "LV")}
MARKERS = "osD^"
TARGET = 1e-5


def key(row):
    return row["tier"] if row["renderer"] == "smash" else row["renderer"]


def label(row):
    return NAMES[key(row)][1] + f" {row['threads']}T"


def chart(scene, rows, path):
    rows = [r for r in rows if r["ms"] > 0 and r["rmse"] > 0 and math.isfinite(r["rmse"])]
    fig, ax = plt.subplots(figsize=(10, 5.2), dpi=110, layout="constrained")
    for r in rows:
        ax.scatter(r["ms"], r["rmse"], s=60, color=COLOURS[key(r)], marker=MARKERS[(r["threads"] - 1) % 4],
                   zorder=3)
        # A and F points of a thread count lie close, and so do LP and LV: labels apart.
        below = key(r) in ("accurate", "lavapipe")
        ax.annotate(label(r), (r["ms"], r["rmse"]), xytext=(7, -13 if below else 5), textcoords="offset points",
                    color=COLOURS[key(r)], fontsize=9)
    front = []
    for r in sorted(rows, key=lambda r: (r["ms"], r["rmse"])):
        if not front or r["rmse"] < front[-1]["rmse"]:
            front.append(r)
    if len(front) > 1:
        ax.step([r["ms"] for r in front], [r["rmse"] for r in front], where="post", color="grey",
                linestyle="--", linewidth=1.2, label="Pareto front")
    ax.axhline(TARGET, color=COLOURS["accurate"], linestyle=":", linewidth=1, label="target 1e-5 (accurate)")
    handles, _ = ax.get_legend_handles_labels()
    for k, (name, short) in NAMES.items():
        if any(key(r) == k for r in rows):
            handles.append(Patch(color=COLOURS[k], label=f"{name} ({short})"))
    for t in sorted({r["threads"] for r in rows}):
        handles.append(ax.scatter([], [], color="grey", marker=MARKERS[(t - 1) % 4],
                                  label=f"{t} thread{'s' if t > 1 else ''}"))
    ax.set_yscale("log")
    ax.set_xlim(left=0)
    ax.set_xlabel("frame time, ms (median)")
    ax.set_ylabel("RMSE vs the double-precision reference")
    ax.set_title(f"time vs error: {scene} (PEER_SCENE, 1920x1080)")
    ax.grid(True, which="major", color="#e1e1e1")
    ax.legend(handles=handles, loc="center left", bbox_to_anchor=(1.01, 0.5), frameon=True)
    fig.savefig(path)
    plt.close(fig)


def fail(message):
    print(f"plot_time_vs_error: {message}", file=sys.stderr)
    sys.exit(2)


def read_rows(path):
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            rows = list(reader)
            columns = set(reader.fieldnames or [])
    except OSError as e:
        fail(f"cannot read {path}: {e.strerror}; give the time_vs_error.csv that time_vs_error --out DIR wrote")
    missing = {"scene", "renderer", "tier", "threads", "ms", "rmse"} - columns
    if missing:
        fail(f"{path} has no column {', '.join(sorted(missing))}: it is not a time_vs_error.csv")
    for n, r in enumerate(rows, start=2):  # line 1 is the header
        try:
            r["ms"], r["rmse"], r["threads"] = float(r["ms"]), float(r["rmse"]), int(r["threads"])
        except (TypeError, ValueError):
            fail(f"{path}:{n}: not a time_vs_error row (scene,renderer,tier,threads,ms,rmse,...): {r}")
        if key(r) not in NAMES:
            fail(f"{path}:{n}: unknown renderer/tier {r['renderer']}/{r['tier']}")
        if r["threads"] < 1:
            fail(f"{path}:{n}: threads is {r['threads']}, not a thread count")
    if not rows:
        fail(f"{path} has no rows")
    return rows


def main(argv):
    if len(argv) not in (2, 3):
        fail("usage: plot_time_vs_error.py CSV [OUT_DIR]")
    rows = read_rows(argv[1])
    out = argv[2] if len(argv) == 3 else os.path.dirname(os.path.abspath(argv[1]))
    os.makedirs(out, exist_ok=True)
    for scene in dict.fromkeys(r["scene"] for r in rows):  # in the CSV's order
        path = os.path.join(out, f"time_vs_error_{scene}.png")
        chart(scene, [r for r in rows if r["scene"] == scene], path)
        print(f"wrote {path}")


if __name__ == "__main__":
    main(sys.argv)
