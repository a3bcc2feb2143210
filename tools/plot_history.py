#!/usr/bin/python3
"""Plots latdem time histories: each probe's ux and uy, each wall's reaction
along the direction the walls load the specimen (run_info.reaction_components:
a moving wall's along its motion, a held wall's along the others' motion) and,
for runs with breakable springs, the broken-spring count, against time, one
line per run folder, in one PNG.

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


def in_order(items):
    """The items without repeats, in their first order."""
    return list(dict.fromkeys(items))


def history_panels(histories, cases):
    """[(column, axis label, scale)] of the panels that every run's columns can fill:
    the probes' ux and uy, the walls' loading reactions, the broken springs; the
    energies where a run records none of those (no probe, no wall, no fracture)."""
    columns = in_order(c for h in histories for c in h)
    probes = [c[:-3] for c in columns if c.endswith("_ux")]
    reactions = in_order(f"{wall}_R{axis}" for case in cases for wall, axis in run_info.reaction_components(case))
    panels = [(f"{p}_ux", f"$u_{{{p}}}$ (mm)", 1e3) for p in probes]
    panels += [(f"{p}_uy", f"$q_{{{p}}}$ (mm)", 1e3) for p in probes]
    panels += [(c, f"reaction on {c[:-3]}, $R_{c[-1]}$ (kN)", 1e-3) for c in reactions if c in columns]
    if any(case.get("fracture") is not None for case in cases) and "broken_springs" in columns:
        panels.append(("broken_springs", "broken springs", 1.0))
    if not panels:
        panels = [(c, f"{c.replace('_', ' ')} (J)", 1.0) for c in ("kinetic_energy", "elastic_energy")
                  if c in columns]
    if not panels:
        sys.exit("plot_history: the runs' history.csv has no probe, wall, fracture or energy column to plot")
    return panels


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    target = Path(sys.argv[1])
    paths, given = [], []
    for arg in sys.argv[2:]:
        path, _, label = arg.partition("=")
        paths.append(Path(path))
        given.append(label)
    cases = [run_info.read_case(p) for p in paths]
    common, own = run_info.split_common(cases)
    runs = [(given[k] or own[k], read_history(p)) for k, p in enumerate(paths)]
    title = cases[0].get("title", "")
    if len(paths) == 1 and not given[0]:
        common, runs = own[0], [(paths[0].name, runs[0][1])]

    panels = history_panels([h for _, h in runs], cases)
    fig, axes = plt.subplots(len(panels), 1, figsize=(7, 2.4 * len(panels) + 0.4), sharex=True)
    axes = axes if len(panels) > 1 else [axes]
    for ax, (column, label, scale) in zip(axes, panels):
        for k, (name, h) in enumerate(runs):
            if column not in h:
                continue  # a run without this probe or wall
            # Later runs dashed, so that lines lying on each other stay visible.
            ax.plot([t * 1e3 for t in h["time"]], [v * scale for v in h[column]], label=name, lw=1.2,
                    ls=["-", "--", "-.", ":"][k % 4])
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    # One legend, on the first panel every run has a line in.
    legend_axis = next((ax for ax in axes if len(ax.get_lines()) == len(runs)), axes[0])
    legend_axis.legend(loc="best", fontsize=8)
    axes[0].set_title("\n".join(t for t in (title, common) if t), fontsize=9)
    axes[-1].set_xlabel("time (ms)")
    fig.tight_layout()
    target.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(target, dpi=130)
    print(f"wrote {target}")


if __name__ == "__main__":
    main()
