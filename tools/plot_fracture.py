#!/usr/bin/python3
"""Figures of latdem fracture runs, like the paper's Figs. 8-10: the reaction
on a wall and the broken-spring count against time for several runs on one
plot, and crack pictures (the lattice, broken springs drawn thick) at given
times.

Usage: tools/plot_fracture.py OUT_DIR RUN_DIR[=LABEL] ... [--wall AB] [--times 1.7e-3 2.0e-3 2.3e-3]
"""
import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def column(rows, name):
    return [float(r[name]) for r in rows]


def reaction_plot(runs, wall, target):
    fig, (ax_r, ax_b) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    for label, d in runs:
        h = read_csv(d / "history.csv")
        t = [x * 1e3 for x in column(h, "time")]
        ax_r.plot(t, [-x * 1e-3 for x in column(h, f"{wall}_Rx")], label=label, lw=1.2)
        ax_b.plot(t, column(h, "broken_springs"), label=label, lw=1.2)
    ax_r.set_ylabel(f"compressive reaction on {wall} (kN)")
    ax_b.set_ylabel("broken springs")
    ax_b.set_xlabel("time (ms)")
    for ax in (ax_r, ax_b):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(target, dpi=130)
    plt.close(fig)
    print(f"wrote {target}")


def crack_picture(label, d, t, target):
    nodes = read_csv(d / "particles.csv")
    x = column(nodes, "x")
    y = column(nodes, "y")
    breaks = [b for b in read_csv(d / "breaks.csv") if float(b["time"]) <= t]
    segments = [((x[int(b["node_i"])] * 1e3, y[int(b["node_i"])] * 1e3), (x[int(b["node_j"])] * 1e3, y[int(b["node_j"])] * 1e3))
                for b in breaks]
    fig, ax = plt.subplots(figsize=(10, 2.9))
    ax.scatter([v * 1e3 for v in x], [v * 1e3 for v in y], s=0.15, color="0.7", linewidths=0)
    ax.add_collection(LineCollection(segments, colors="black", linewidths=1.6))
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_title(f"{label}: t = {t * 1e3:.2f} ms, {len(breaks)} broken springs")
    fig.tight_layout()
    fig.savefig(target, dpi=130)
    plt.close(fig)
    print(f"wrote {target}")


def main():
    args = sys.argv[1:]
    if len(args) < 2:
        sys.exit(__doc__)
    out = Path(args.pop(0))
    wall, times, runs = "AB", [1.70e-3, 2.00e-3, 2.30e-3], []
    while args:
        a = args.pop(0)
        if a == "--wall":
            wall = args.pop(0)
        elif a == "--times":
            times = []
            while args and not args[0].startswith("--"):
                times.append(float(args.pop(0)))
        else:
            path, _, label = a.partition("=")
            runs.append((label or Path(path).name, Path(path)))
    out.mkdir(parents=True, exist_ok=True)
    reaction_plot(runs, wall, out / "fig8-reaction-and-breaks.png")
    for label, d in runs:
        for t in times:
            crack_picture(label, d, t, out / f"cracks-{d.name}-{t * 1e3:.2f}ms.png")


if __name__ == "__main__":
    main()
