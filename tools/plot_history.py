#!/usr/bin/python3
"""Plots latdem time histories: each probe's ux and uy and each wall's Rx
against time, one line per run folder, in one PNG.

Each run is named by what its resolved-case.toml says (spring model or FEM,
kinematics, Poisson's ratio, strength, defects): what all runs share goes to
the title, what tells them apart to the legend. RUN_DIR=LABEL names a run
LABEL instead.

Usage: tools/plot_history.py OUT.png RUN_DIR[=LABEL] [RUN_DIR[=LABEL] ...]
"""
import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
import run_info  # noqa: E402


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
    paths, given = [], []
    for arg in sys.argv[2:]:
        path, _, label = arg.partition("=")
        paths.append(Path(path))
        given.append(label)
    common, own = run_info.split_common([run_info.read_case(p) for p in paths])
    runs = [(given[k] or own[k], read_history(p)) for k, p in enumerate(paths)]
    title = run_info.read_case(paths[0]).get("title", "")
    if len(paths) == 1 and not given[0]:
        common, runs = own[0], [(paths[0].name, runs[0][1])]

    columns = list(runs[0][1].keys())
    probes = [c[:-3] for c in columns if c.endswith("_ux")]
    walls = [c[:-3] for c in columns if c.endswith("_Rx")]
    panels = [(f"{p}_ux", f"$u_{{{p}}}$ (mm)", 1e3) for p in probes]
    panels += [(f"{p}_uy", f"$q_{{{p}}}$ (mm)", 1e3) for p in probes]
    panels += [(f"{w}_Rx", f"reaction on {w}, $R_x$ (kN)", 1e-3) for w in walls]

    fig, axes = plt.subplots(len(panels), 1, figsize=(7, 2.4 * len(panels) + 0.4), sharex=True)
    axes = axes if len(panels) > 1 else [axes]
    for ax, (column, label, scale) in zip(axes, panels):
        for k, (name, h) in enumerate(runs):
            # Later runs dashed, so that lines lying on each other stay visible.
            ax.plot([t * 1e3 for t in h["time"]], [v * scale for v in h[column]], label=name, lw=1.2,
                    ls=["-", "--", "-.", ":"][k % 4])
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0].legend(loc="best", fontsize=8)
    axes[0].set_title("\n".join(t for t in (title, common) if t), fontsize=9)
    axes[-1].set_xlabel("time (ms)")
    fig.tight_layout()
    target.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(target, dpi=130)
    print(f"wrote {target}")


if __name__ == "__main__":
    main()
