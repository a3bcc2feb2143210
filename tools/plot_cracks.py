#!/usr/bin/python3
"""The pictures a fracture paper shows, from one latdem run with breakable
springs: the crack path coloured by the time each spring broke, over the
specimen's particles (cracks-time.png); the crack-tip speed against time
with the material's Rayleigh speed c_R marked where the tracker measured a
tip speed (else the picture says why not), and the reach of the crack
front latdem measures against time, with its speed and c_R
(crack-speed.png); and the
reaction of each moving wall against its displacement (reaction.png).

Reads RUN_DIR/particles.csv, breaks.csv, crack.csv, history.csv,
summary.json and resolved-case.toml (latdem's outputs), writes the PNGs into
OUT_DIR (default RUN_DIR).

Usage: tools/plot_cracks.py RUN_DIR [OUT_DIR]
"""
import csv
import math
import sys
import textwrap
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
import run_info  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def motion_at(m, t):
    """A wall component's prescribed displacement at time t (the case file's forms), or None if free."""
    if m in (None, "free"):
        return None
    if m == "fixed":
        return 0.0
    if isinstance(m, (int, float)):
        return float(m)
    if "velocity" in m:
        d = m["velocity"] * t
        end = m["end_displacement"]
        return max(d, end) if m["velocity"] < 0 else min(d, end)
    rows = m["table"]
    ts, vs = [r[0] for r in rows], [r[1] for r in rows]
    return float(np.interp(t, ts, vs))


def crack_picture(run, out, case, summary):
    particles = read_csv(run / "particles.csv")
    breaks = read_csv(run / "breaks.csv")
    x = np.array([float(p["x"]) for p in particles])
    y = np.array([float(p["y"]) for p in particles])
    fig, ax = plt.subplots(figsize=(9, 9 * min(1.2, max(0.25, np.ptp(y) / max(np.ptp(x), 1e-30))) + 1.0))
    ax.scatter(x * 1e3, y * 1e3, s=0.3, color="0.75", linewidths=0, label="particles")
    if breaks:
        segs = [
            [(x[int(b["node_i"])] * 1e3, y[int(b["node_i"])] * 1e3), (x[int(b["node_j"])] * 1e3, y[int(b["node_j"])] * 1e3)]
            for b in breaks
        ]
        times = np.array([float(b["time"]) for b in breaks]) * 1e3
        lines = LineCollection(segs, array=times, cmap="viridis", linewidths=1.6)
        ax.add_collection(lines)
        fig.colorbar(lines, ax=ax, label="time of breaking (ms)", shrink=0.8)
    cracks = summary.get("fracture", {}).get("cracks", {})
    for b in cracks.get("branches", []):
        ax.plot(b["position"][0] * 1e3, b["position"][1] * 1e3, "x", color="tab:red", ms=6)
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    facts = "; ".join(text for _, text in run_info.describe(case))
    ax.set_title(
        f"{facts}\n{len(breaks)} broken springs, coloured by the time they broke; "
        f"{len(cracks.get('branches', []))} branch events (x)",
        fontsize=8,
    )
    fig.tight_layout()
    fig.savefig(out / "cracks-time.png", dpi=150)
    plt.close(fig)


def tip_speeds(run):
    """{tip id: [(time ms, speed m/s)]} from crack.csv: the rows whose tip's speed window was full."""
    by_tip = {}
    for r in read_csv(run / "crack.csv"):
        if r["speed"] and r["tip"] and math.isfinite(float(r["speed"])):
            by_tip.setdefault(r["tip"], []).append((float(r["time"]) * 1e3, float(r["speed"])))
    return by_tip


def tip_speed_missing(cracks, by_tip, breaks):
    """Why no crack-tip speed was measured, or None where one was. latdem writes
    peak_crack_speed = null with a note saying why; runs before that wrote 0."""
    peak = cracks.get("peak_crack_speed")
    if peak and by_tip:
        return None
    if not breaks:
        return "no spring broke"
    note = cracks.get("peak_crack_speed_note")
    if note:
        # The note reads 'not measured: WHY; see front_speed'; the title says the rest itself.
        note = note.removeprefix("not measured:").strip()
        return note.removesuffix("; see front_speed").strip()
    return "no crack tip ran long enough to fill its speed window"


def crack_roots(cracks):
    """{crack id: the crack it is part of at the end} from summary.json's merges
    (a merge keeps the lower id); ids not listed are their own."""
    kept = {m["absorbed"]: m["kept"] for m in cracks.get("merges", [])}

    def root(c):
        while c in kept:
            c = kept[c]
        return c
    return root


def front_rows(run, cracks):
    """crack.csv's rows (one per break) of the crack whose front is drawn: the one
    latdem measured (summary.json's front_speed.crack), else the one reaching
    farthest from its first break, as latdem picks it: the front of one crack,
    not the distance between two cracks that grow apart."""
    root = crack_roots(cracks)
    by_crack = {}
    for r in read_csv(run / "crack.csv"):
        if r["crack"]:
            by_crack.setdefault(root(int(r["crack"])), []).append(r)
    if not by_crack:
        return []
    front = cracks.get("front_speed")
    if isinstance(front, dict) and front.get("crack") in by_crack:
        return by_crack[front["crack"]]
    return max(by_crack.values(), key=lambda rows: front_reach(rows)[1][-1])


def front_reach(rows):
    """A crack's front reach against time: after each of its breaks, the farthest
    any of its break midpoints lies from its first, as (times s, reach m)."""
    t = np.array([float(r["time"]) for r in rows])
    xy = np.array([[float(r["x"]), float(r["y"])] for r in rows])
    order = np.argsort(t, kind="stable")
    t, xy = t[order], xy[order]
    return t, np.maximum.accumulate(np.hypot(*(xy - xy[0]).T))


def fit_front_speed(t, reach):
    """(speed m/s, window mask): the least-squares slope of reach against time over
    the breaks between 10 % and 90 % of the final reach, where the front runs
    (before it, the first few breaks around the start; after it, the last ones at
    the specimen's edge); None where that window holds fewer than three breaks or
    only one time (breaks in one step give no speed)."""
    window = (reach >= 0.1 * reach[-1]) & (reach <= 0.9 * reach[-1])
    if reach[-1] <= 0 or window.sum() < 3 or len(np.unique(t[window])) < 2:
        return None
    t0 = t[window].mean()  # about the mean: times are 1e-6 s and alike
    return float(np.polyfit(t[window] - t0, reach[window], 1)[0]), window


def front_panel(ax, rows, cracks, c_r):
    """The crack front's reach against time, with lines of the fitted front speed
    and of c_R through the middle of the fit window, to compare slopes by eye.
    Returns the panel's title."""
    t, reach = front_reach(rows)
    crack = crack_roots(cracks)(int(rows[0]["crack"]))
    ax.step(t * 1e3, reach * 1e3, where="post", lw=1.2, color="tab:blue",
            label=f"crack {crack}: farthest break from its first")
    fit = fit_front_speed(t, reach)
    if fit is not None:
        speed, window = fit
        t0, r0 = t[window].mean(), reach[window].mean()
        span = np.array([t[window].min(), t[window].max()])
        ax.plot(span * 1e3, (r0 + speed * (span - t0)) * 1e3, color="tab:green", lw=1.6,
                label=f"fit over 10-90 % of the reach: {speed:.0f} m/s")
        if c_r:
            ax.plot(span * 1e3, (r0 + c_r * (span - t0)) * 1e3, color="tab:red", lw=1.0, ls="--",
                    label=f"slope c_R = {c_r:.0f} m/s")
    ax.set_xlabel("time (ms)")
    ax.set_ylabel("crack front reach (mm)")
    ax.legend(fontsize=7, loc="best")
    ax.grid(alpha=0.3)
    # latdem's own measurement where the run has one (summary.json), else the fit's.
    front = cracks.get("front_speed")
    if isinstance(front, dict) and front.get("speed") is not None:
        speed, source = front["speed"], "summary.json"
    elif fit is not None:
        speed, source = fit[0], "fit"
    else:
        return f"crack {crack}'s front speed not measured (its breaks span too few time steps)"
    return f"crack {crack}'s front speed {speed:.0f} m/s ({source})" + (f" = {speed / c_r:.2f} c_R" if c_r else "")


def tip_panel(ax, by_tip, cracks, c_r):
    # The tips that ran farthest (most samples) in colour; the rest in grey.
    ranked = sorted(by_tip.items(), key=lambda kv: -len(kv[1]))
    for k, (tip, pts) in enumerate(ranked):
        t, v = zip(*pts)
        if k < 6:
            ax.plot(t, v, ".-", ms=3, lw=0.6, label=f"tip {tip}")
        else:
            ax.plot(t, v, ".", ms=2, color="0.7")
    if c_r:
        ax.axhline(c_r, color="tab:red", lw=1.2, label=f"c_R = {c_r:.0f} m/s")
        s = cracks.get("shear_wave_speed")
        if s:
            ax.axhline(s, color="tab:red", lw=0.8, ls="--", label=f"c_S = {s:.0f} m/s")
    ax.set_xlabel("time (ms)")
    ax.set_ylabel("crack-tip speed (m/s)")
    ax.legend(fontsize=7, loc="best")
    ax.grid(alpha=0.3)
    peak = cracks["peak_crack_speed"]
    return f"peak crack-tip speed {peak:.0f} m/s" + (f" = {peak / c_r:.2f} c_R" if c_r else "")


def speed_title(cracks, by_tip, breaks):
    """'tip speed not measured (why)' where no crack-tip speed was measured, else None."""
    why = tip_speed_missing(cracks, by_tip, breaks)
    return None if why is None else f"tip speed not measured ({why})"


def speed_picture(run, out, summary):
    """The crack-tip speeds against time where the tracker measured any, and a
    crack front's reach against time whenever springs broke: a crack of many
    short tips has no tip speed, but its front still runs."""
    cracks = summary.get("fracture", {}).get("cracks", {})
    c_r = cracks.get("rayleigh_speed")
    breaks = read_csv(run / "breaks.csv")
    by_tip = tip_speeds(run)
    missing = speed_title(cracks, by_tip, breaks)
    rows = front_rows(run, cracks) if breaks else []
    panels = (0 if missing else 1) + (1 if rows else 0)
    fig, axes = plt.subplots(max(panels, 1), 1, figsize=(8, 4.5 if panels < 2 else 8), squeeze=False)
    axes = list(axes[:, 0])
    titles = [missing] if missing else [tip_panel(axes.pop(0), by_tip, cracks, c_r)]
    if rows:
        titles.append(front_panel(axes.pop(0), rows, cracks, c_r))
    if panels == 0:
        axes[0].axis("off")
        axes[0].text(0.5, 0.5, "no crack to measure", ha="center", va="center", transform=axes[0].transAxes)
    fig.axes[0].set_title("\n".join(textwrap.fill(t, 110) for t in titles), fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "crack-speed.png", dpi=150)
    plt.close(fig)


def reaction_picture(run, out, case):
    history = read_csv(run / "history.csv")
    t = np.array([float(r["time"]) for r in history])
    fig, ax = plt.subplots(figsize=(7, 4.5))
    drawn = 0
    for w in case.get("walls", []):
        for comp, axis in (("ux", "x"), ("uy", "y")):
            m = w.get(comp)
            if not isinstance(m, dict):
                continue  # fixed, free or constant: no displacement to plot against
            name = w["name"]
            column = f"{name}_R{axis}"
            if column not in history[0]:
                continue
            d = np.array([motion_at(m, ti) for ti in t])
            r = np.array([float(row[column]) for row in history])
            ax.plot(np.abs(d) * 1e3, np.abs(r) / 1e3, lw=1.2, label=f"wall {name}, |R{axis}| against |u{axis}|")
            drawn += 1
    if drawn == 0:
        plt.close(fig)
        return
    ax.set_xlabel("wall displacement (mm)")
    ax.set_ylabel("reaction (kN)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "reaction.png", dpi=150)
    plt.close(fig)


def main(argv):
    if len(argv) not in (2, 3):
        print(__doc__, file=sys.stderr)
        return 2
    run = Path(argv[1])
    out = Path(argv[2]) if len(argv) == 3 else run
    case = run_info.read_case(run)
    summary = run_info.read_summary(run)
    if "fracture" not in summary:
        print(f"plot_cracks: {run} is not a run with breakable springs (no fracture in summary.json)", file=sys.stderr)
        return 2
    # Only once the run is known to be one: a wrong argument leaves nothing behind.
    out.mkdir(parents=True, exist_ok=True)
    crack_picture(run, out, case, summary)
    speed_picture(run, out, summary)
    reaction_picture(run, out, case)
    for name in ("cracks-time.png", "crack-speed.png", "reaction.png"):
        if (out / name).exists():
            print(out / name)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
