#!/usr/bin/python3
"""Plots the load-displacement curve of latdem runs, one line per run folder,
in one PNG, and writes the curves as a table beside it (OUT.csv: run,
displacement_m, load_N).

The load is the loading wall's reaction along the axis it moves (--wall NAME,
or the first wall that moves: run_info.reaction_components), as a magnitude.
The displacement is that wall's along the same axis, as a magnitude too: a sequentially linear
analysis (solver = "static" with [fracture]) writes it for each event in
events.csv (the load factor times the wall's end-time displacement); a
dynamic run's is the wall's motion at the row's time, read from its
resolved-case.toml (a constant velocity to an end displacement, or a fixed
wall). With --cmod A B the displacement is instead the opening between two
probes, u_x(B) - u_x(A) (say the notch's lips: the crack mouth opening
displacement), which every run writes in history.csv.

Snap-back shows as it is: where the load and the displacement both fall.

Usage: tools/plot_load_displacement.py OUT.png RUN_DIR[=LABEL] [RUN_DIR[=LABEL] ...]
                                       [--wall NAME] [--cmod PROBE_A PROBE_B]
"""
import argparse
import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
import run_info  # noqa: E402


def read_table(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"{path} has no rows")
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def loading_wall(case, name):
    """(wall name, axis) of the wall whose reaction is the load."""
    moving = [(w, axis) for w, axis in run_info.reaction_components(case)
              if any(c.get("name") == w and run_info.moves(c.get(f"u{axis}")) for c in case.get("walls", []))]
    if name is not None:
        moving = [(w, axis) for w, axis in moving if w == name]
        if not moving:
            sys.exit(f"plot_load_displacement: no wall named {name!r} moves in the run")
    if not moving:
        sys.exit("plot_load_displacement: no wall moves in the run: name one with --wall, or use --cmod")
    return moving[0]


def wall_motion(case, wall, axis, times):
    """The wall's displacement along axis at each time (m), from the case file's motion."""
    motion = next(w for w in case["walls"] if w.get("name") == wall).get(f"u{axis}")
    if isinstance(motion, dict) and "velocity" in motion:
        v, end = motion["velocity"], motion.get("end_displacement")
        return [v * t if end is None or abs(v * t) < abs(end) else end for t in times]
    if isinstance(motion, (int, float)) and not isinstance(motion, bool):
        return [float(motion)] * len(times)
    sys.exit(f"plot_load_displacement: wall {wall}'s u{axis} is a {type(motion).__name__} motion this tool does not "
             "read (a velocity to an end displacement, or a fixed value): use --cmod")


def curve(run_dir, wall_name, cmod):
    """(displacement list in m, load list in N, wall, axis) of one run."""
    case = run_info.read_case(run_dir)
    history = read_table(Path(run_dir) / "history.csv")
    wall, axis = loading_wall(case, wall_name)
    load = [abs(r) for r in history[f"{wall}_R{axis}"]]
    if cmod:
        a, b = cmod
        for p in (a, b):
            if f"{p}_ux" not in history:
                sys.exit(f"plot_load_displacement: {run_dir} has no probe {p!r} (its history.csv)")
        return [ub - ua for ua, ub in zip(history[f"{a}_ux"], history[f"{b}_ux"])], load, wall, axis
    events = Path(run_dir) / "events.csv"
    if events.exists():
        table = read_table(events)
        # history.csv's first row is t = 0, at rest; then one row an event.
        return [0.0] + [abs(x) for x in table[f"{wall}_u{axis}"]], load, wall, axis
    return [abs(x) for x in wall_motion(case, wall, axis, history["time"])], load, wall, axis


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("out")
    parser.add_argument("runs", nargs="+", metavar="RUN_DIR[=LABEL]")
    parser.add_argument("--wall", help="the wall whose reaction is the load (default: the first that moves)")
    parser.add_argument("--cmod", nargs=2, metavar=("PROBE_A", "PROBE_B"),
                        help="the displacement is u_x(B) - u_x(A) of two probes")
    args = parser.parse_args()
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    rows = []
    for spec in args.runs:
        run_dir, _, label = spec.partition("=")
        if not (Path(run_dir) / "history.csv").exists():
            sys.exit(f"plot_load_displacement: {run_dir} is not a run folder (no history.csv)")
        u, load, wall, axis = curve(run_dir, args.wall, args.cmod)
        if len(u) != len(load):
            sys.exit(f"plot_load_displacement: {run_dir}: events.csv and history.csv have different row counts")
        case = run_info.read_case(run_dir)
        how = "static (SLA)" if case.get("solver") == "static" else "dynamic"
        label = label or f"{Path(run_dir).name} ({how})"
        ax.plot([1e6 * x for x in u], [1e-3 * f for f in load], marker="." if how != "dynamic" else None, label=label)
        rows += [(label, x, f) for x, f in zip(u, load)]
    xlabel = (f"CMOD $u_x$({args.cmod[1]}) $-$ $u_x$({args.cmod[0]}) (µm)" if args.cmod
              else f"displacement of wall {wall}, $u_{axis}$ (µm)")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(f"load $|R_{axis}|$ on wall {wall} (kN)")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.out, dpi=150)
    table = Path(args.out).with_suffix(".csv")
    with open(table, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["run", "displacement_m", "load_N"])
        w.writerows(rows)
    print(f"{args.out}, {table}")


if __name__ == "__main__":
    main()
