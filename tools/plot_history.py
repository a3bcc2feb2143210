#!/usr/bin/python3
"""Plots latdem time histories: each probe's ux and uy and each wall's Rx
against time, one line per run folder, in one PNG.

Usage: tools/plot_history.py OUT.png RUN_DIR[=LABEL] [RUN_DIR[=LABEL] ...]
"""
import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_history(run_dir):
    with open(Path(run_dir) / "history.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"{run_dir}/history.csv has no rows")
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    target = Path(sys.argv[1])
    runs = []
    for arg in sys.argv[2:]:
        path, _, label = arg.partition("=")
        runs.append((label or Path(path).name, read_history(path)))

    columns = list(runs[0][1].keys())
    probes = [c[:-3] for c in columns if c.endswith("_ux")]
    walls = [c[:-3] for c in columns if c.endswith("_Rx")]
    panels = [(f"{p}_ux", f"$u_{{{p}}}$ (mm)", 1e3) for p in probes]
    panels += [(f"{p}_uy", f"$q_{{{p}}}$ (mm)", 1e3) for p in probes]
    panels += [(f"{w}_Rx", f"reaction on {w}, $R_x$ (kN)", 1e-3) for w in walls]

    fig, axes = plt.subplots(len(panels), 1, figsize=(7, 2.4 * len(panels)), sharex=True)
    axes = axes if len(panels) > 1 else [axes]
    for ax, (column, label, scale) in zip(axes, panels):
        for name, h in runs:
            ax.plot([t * 1e3 for t in h["time"]], [v * scale for v in h[column]], label=name, lw=1.2)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0].legend(loc="best", fontsize=8)
    axes[-1].set_xlabel("time (ms)")
    fig.tight_layout()
    target.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(target, dpi=130)
    print(f"wrote {target}")


if __name__ == "__main__":
    main()
