#!/usr/bin/python3
"""Figures of latdem fracture runs, like the paper's Figs. 8-10: the reaction
on a wall and the broken-spring count against time for several runs on one
plot (fig8-reaction-and-breaks.png), and crack pictures at given times
(cracks-<run folder>-<t>ms.png): the lattice in its reference configuration,
intact springs thin and grey, broken springs thick and black, the case's
defects (hole, slit, weak zone) outlined.

Each run is named by what its resolved-case.toml says: the case kind
(homogeneous or heterogeneous strengths) and the strength sigma_0 (with the
distribution's spread). A =LABEL after a run folder is put in front of that.

Usage: tools/plot_fracture.py OUT_DIR RUN_DIR[=LABEL] ... [--wall AB] [--times 1.7e-3 2.0e-3 2.3e-3]
(default wall: AB where the runs have it, else the first wall the first run is
loaded through, its reaction along the loading; default times: the paper's
where every run lasts to 2.3 ms, else 1/2, 3/4 and all of the shortest run)
"""
import csv
import io
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Circle, Rectangle  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
import run_info  # noqa: E402
from plot_specimen import read_vtu  # noqa: E402

DEFECT_COLOUR = "tab:red"
# Intact springs: thin, light enough for the black broken springs to stand out.
INTACT_COLOUR = "0.62"


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def column(rows, name):
    return [float(r[name]) for r in rows]


class Run:
    def __init__(self, path, prefix):
        self.dir = Path(path)
        self.case = run_info.read_case(self.dir)
        if self.case.get("fracture") is None:
            sys.exit(f"{self.dir}: its resolved-case.toml has no [fracture]: not a fracture run")
        self.label = run_info.fracture_label(self.case)
        if prefix:
            self.label = f"{prefix}: {self.label}"


def default_wall(runs):
    """The wall whose reaction Fig. 8 shows: the paper's AB where the runs have it,
    else the first wall through which the first run is loaded; None without walls."""
    names = [w.get("name") for r in runs for w in r.case.get("walls", [])]
    if "AB" in names:
        return "AB"
    components = run_info.reaction_components(runs[0].case)
    return components[0][0] if components else (names[0] if names else None)


def wall_reaction(run, wall, h):
    """(values in kN, axis, 'compressive' / 'tensile' / None) of the wall's reaction
    along the axis it loads the specimen, signed so that the load it carries is
    positive where the wall sits on an edge of the specimen (the paper's
    compressive reaction on AB); None where this run has no such wall."""
    axes = [axis for name, axis in run_info.reaction_components(run.case) if name == wall] or ["x"]
    axis = axes[0]
    if f"{wall}_R{axis}" not in h[0]:
        return None
    r = np.array(column(h, f"{wall}_R{axis}")) * 1e-3
    outward = run_info.outward_sign(run.case, wall, axis)
    if outward is None:
        return r, axis, None
    compression = outward * r
    # Whichever the wall mostly carries: a pushed plate's compression, a pulled bar's tension.
    if compression.max() >= -compression.min():
        return compression, axis, "compressive"
    return -compression, axis, "tensile"


def reaction_plot(runs, wall, target):
    """The wall's reaction (a panel of its own, where the runs have walls) and the
    broken springs against time, one line per run."""
    if wall:
        fig, (ax_r, ax_b) = plt.subplots(2, 1, figsize=(7.5, 6.5), sharex=True)
    else:  # a specimen under loads alone: no reaction to show
        fig, ax_b = plt.subplots(figsize=(7.5, 3.6))
        ax_r = None
    panels = [ax for ax in (ax_r, ax_b) if ax is not None]
    kinds, end = set(), 0.0
    for run in runs:
        h = read_csv(run.dir / "history.csv")
        t = [x * 1e3 for x in column(h, "time")]
        end = max(end, t[-1] * 1e-3)
        reaction = wall_reaction(run, wall, h) if wall else None
        if reaction is not None:
            values, axis, kind = reaction
            kinds.add((axis, kind))
            ax_r.plot(t, values, label=run.label, lw=1.2)
        ax_b.plot(t, column(h, "broken_springs"), label=run.label, lw=1.2)
    # Where the loading stops, if every run stops it at the same time while it runs.
    stops = {run_info.wall_stop(r.case) for r in runs}
    if len(stops) == 1 and None not in stops and next(iter(stops))[0] <= end:
        ts, name, disp = stops.pop()
        ts *= 1e3
        for ax in panels:
            ax.axvline(ts, color="0.4", lw=0.8, ls="--")
        ax_b.annotate(f"{name} stops ({abs(disp) * 1e3:.3g} mm)", (ts, 1), xycoords=("data", "axes fraction"),
                      xytext=(-4, -4), textcoords="offset points", ha="right", va="top", fontsize=8, color="0.3")
    if ax_r is not None:
        if len(kinds) == 1:
            axis, kind = kinds.pop()
            ax_r.set_ylabel(f"{kind + ' reaction' if kind else 'reaction'} on {wall}, $R_{axis}$ (kN)")
        else:
            ax_r.set_ylabel(f"reaction on {wall} (kN)")
        if ax_r.get_lines():
            ax_r.legend(fontsize=8, loc="upper left")
        else:
            ax_r.text(0.5, 0.5, f"no run has a wall {wall}", ha="center", va="center", transform=ax_r.transAxes)
    ax_b.set_ylabel("broken springs")
    ax_b.set_xlabel("time (ms)")
    ax_b.legend(fontsize=8, loc="upper left")
    for ax in panels:
        ax.grid(alpha=0.3)
    common, _ = run_info.split_common([r.case for r in runs])
    heading = f"Reaction on {wall} and broken springs" if wall else "Broken springs (no walls: loads alone)"
    panels[0].set_title(heading + (f"\n{common}" if len(runs) > 1 and common else ""), fontsize=9)
    fig.tight_layout()
    fig.savefig(target, dpi=130)
    plt.close(fig)
    print(f"wrote {target}")


def lattice_springs(xy, spacing):
    """Every pair of particles one lattice spacing apart (the lattice's springs), as index pairs."""
    cell = 1.01 * spacing
    keys = np.floor(xy / cell).astype(np.int64)
    cells = {}
    for i, (cx, cy) in enumerate(map(tuple, keys)):
        cells.setdefault((cx, cy), []).append(i)
    pairs = []
    for (cx, cy), members in cells.items():
        near = []
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                near += cells.get((cx + dx, cy + dy), [])
        near = np.array(near)
        for i in members:
            d = np.hypot(*(xy[near] - xy[i]).T)
            js = near[(near > i) & (np.abs(d - spacing) < 1e-6 * spacing)]
            pairs += [(i, j) for j in js]
    return np.array(pairs, dtype=np.int64).reshape(-1, 2)


def crosses(a, b, p, q):
    """For segments a[k]-b[k] (arrays of points): does each cross the segment p-q?"""
    def orient(u, v, w):
        return (v[..., 0] - u[..., 0]) * (w[..., 1] - u[..., 1]) - (v[..., 1] - u[..., 1]) * (w[..., 0] - u[..., 0])
    p, q = np.asarray(p, float), np.asarray(q, float)
    return (orient(a, b, p) * orient(a, b, q) < 0) & (orient(p, q, a) * orient(p, q, b) < 0)


def snapshot_springs(run_dir, particles):
    """(springs as index pairs, those broken) from the run's first spring snapshot
    (vtu/springs_000000.vtu, its points in particles.csv's order), or None without
    one: the lattice as built, whatever its kind, and the springs a slit starts broken."""
    path = Path(run_dir) / "vtu" / "springs_000000.vtu"
    if not path.exists():
        return None
    snapshot = read_vtu(path)
    if len(snapshot["points"]) != particles:
        return None
    springs = snapshot["connectivity"].reshape(-1, 2).astype(np.int64)
    return springs, springs[snapshot["broken"] != 0]


class Lattice:
    """The reference lattice of a run: its particles (particles.csv), its springs
    and those broken from the start (from the first spring snapshot; without one,
    on the regular lattice, the neighbours one spacing apart, less those a slit
    crosses) and its breaks."""

    def __init__(self, run):
        nodes = read_csv(run.dir / "particles.csv")
        self.ids = np.array([int(n["node"]) for n in nodes])
        self.xy = np.array([[float(n["x"]), float(n["y"])] for n in nodes])
        self.index = {nid: k for k, nid in enumerate(self.ids)}
        case = run.case
        summary = run_info.read_summary(run.dir) or {}
        self.breaks = read_csv(run.dir / "breaks.csv")
        from_snapshot = snapshot_springs(run.dir, len(self.xy))
        if from_snapshot is not None:
            self.springs, self.initially_broken = from_snapshot
            return
        spacing = summary.get("lattice", {}).get("spacing")
        if not spacing:
            spacing = case["plate"]["length"] / case["lattice"]["subdivisions"]
        self.springs = lattice_springs(self.xy, spacing)
        # The springs a slit crosses start broken (contact only); breaks.csv lists only later breaks.
        cut = np.zeros(len(self.springs), dtype=bool)
        for d in case.get("defects", []):
            if d.get("kind") == "slit":
                a, b = self.xy[self.springs[:, 0]], self.xy[self.springs[:, 1]]
                cut |= crosses(a, b, d["from"], d["to"])
        self.initially_broken = self.springs[cut]
        expected = summary.get("lattice", {}).get("springs")
        if expected is not None and expected != len(self.springs):
            print(f"warning: {run.dir}: found {len(self.springs)} springs between neighbours, "
                  f"summary.json says {expected} (write snapshots, output.vtu = true, for the lattice's own); "
                  "the picture may miss some", file=sys.stderr)

    def segments_mm(self, pairs):
        return np.stack([self.xy[pairs[:, 0]], self.xy[pairs[:, 1]]], axis=1) * 1e3

    def broken_until(self, t):
        """The springs broken at time t: those a slit starts broken and those breaks.csv lists until t."""
        pairs = [(self.index[int(b["node_i"])], self.index[int(b["node_j"])])
                 for b in self.breaks if float(b["time"]) <= t]
        return np.concatenate([self.initially_broken, np.array(pairs, dtype=np.int64).reshape(-1, 2)])


def draw_defects(ax, case):
    handles = []
    for d in case.get("defects", []):
        kind, text = d.get("kind"), run_info.defect_text(d)
        if kind == "hole":
            (cx, cy), r = d["centre"], d["radius"]
            ax.add_patch(Circle((cx * 1e3, cy * 1e3), r * 1e3, fill=False, ec=DEFECT_COLOUR, lw=1.4, zorder=4))
            handles.append(Line2D([], [], ls="none", marker="o", mfc="none", mec=DEFECT_COLOUR, ms=7, label=text))
        elif kind == "slit":
            (x0, y0), (x1, y1) = d["from"], d["to"]
            ax.plot([x0 * 1e3, x1 * 1e3], [y0 * 1e3, y1 * 1e3], color=DEFECT_COLOUR, lw=1.4, zorder=4)
            handles.append(Line2D([], [], color=DEFECT_COLOUR, lw=1.4, label=text))
        elif kind == "weak_zone":
            if "circle" in d:
                (cx, cy), r = d["circle"]["centre"], d["circle"]["radius"]
                ax.add_patch(Circle((cx * 1e3, cy * 1e3), r * 1e3, fill=False, ec=DEFECT_COLOUR, lw=1.2, ls="--",
                                    zorder=4))
            elif "box" in d:
                (x0, y0), (x1, y1) = d["box"]["min"], d["box"]["max"]
                ax.add_patch(Rectangle((x0 * 1e3, y0 * 1e3), (x1 - x0) * 1e3, (y1 - y0) * 1e3, fill=False,
                                       ec=DEFECT_COLOUR, lw=1.2, ls="--", zorder=4))
            handles.append(Line2D([], [], color=DEFECT_COLOUR, lw=1.2, ls="--", label=text))
    return handles


def save_small_png(fig, target, dpi):
    """Saves the figure as a 64-colour palette PNG: the anti-aliased lattice of
    some 50000 springs takes 0.5-0.7 MB in full colour, 0.05-0.15 MB so, and
    looks the same. Full colour where Pillow (a matplotlib dependency) is missing."""
    try:
        from PIL import Image
    except ImportError:
        fig.savefig(target, dpi=dpi, bbox_inches="tight")
        return
    buf = io.BytesIO()
    fig.savefig(buf, dpi=dpi, bbox_inches="tight", format="png")
    buf.seek(0)
    image = Image.open(buf).convert("RGB")
    image.quantize(colors=64, method=Image.Quantize.FASTOCTREE, dither=Image.Dither.NONE).save(target, optimize=True)


def time_text(t, gap=""):
    """'1.70ms' (the paper's times, as the figure names have them), or '22.5us'
    below 0.1 ms, where two decimals of a millisecond would name two times alike."""
    if t >= 1e-4:
        return f"{t * 1e3:.2f}{gap}ms"
    return f"{t * 1e6:.3g}{gap}{'us' if not gap else 'µs'}"


def wall_word(wall, side):
    """'pushed' or 'pulled' for a wall that moves into or out of the specimen at its
    edge, 'held' for one that does not move along the edge's normal."""
    axis, outward = run_info.OUTWARD_NORMALS[side]
    motion = wall.get(f"u{axis}")
    if not run_info.moves(motion):
        return "held"
    if isinstance(motion, dict):
        direction = motion["velocity"] if "velocity" in motion else motion["table"][-1][1]
    else:
        direction = motion
    return "pulled" if direction * outward > 0 else "pushed"


def crack_picture(run, lattice, t, target):
    broken = lattice.broken_until(t)
    broken_keys = {(min(i, j), max(i, j)) for i, j in broken}
    intact = np.array([p for p in map(tuple, lattice.springs) if p not in broken_keys], dtype=np.int64).reshape(-1, 2)
    x_mm, y_mm = lattice.xy[:, 0] * 1e3, lattice.xy[:, 1] * 1e3
    width, height = np.ptp(x_mm), np.ptp(y_mm)
    # The paper's 400 x 100 mm plate on 12 x 3.9 in; a tall specimen no taller than 9 in.
    fig_w, fig_h = 12.0, 12.0 * height / width + 0.9
    if fig_h > 9.0:
        fig_w, fig_h = max(5.0, 8.1 * width / height + 1.0), 9.0
    fig, ax = plt.subplots(figsize=(fig_w, fig_h))
    ax.add_collection(LineCollection(lattice.segments_mm(intact), colors=INTACT_COLOUR, linewidths=0.35,
                                     zorder=1))
    ax.add_collection(LineCollection(lattice.segments_mm(broken), colors="black", linewidths=1.5, zorder=3))
    handles = [Line2D([], [], color=INTACT_COLOUR, lw=1.0, label="intact spring"),
               Line2D([], [], color="black", lw=1.5, label="broken spring")]
    handles += draw_defects(ax, run.case)
    mx, my = 0.035 * width, 0.03 * height
    centre = (0.5 * (x_mm.min() + x_mm.max()), 0.5 * (y_mm.min() + y_mm.max()))
    for w in run.case.get("walls", []):
        side = w.get("nodes")
        if side not in run_info.OUTWARD_NORMALS:
            continue  # a wall on a node set of its own: no edge to name it at
        text = f"{w['name']} ({wall_word(w, side)})"
        if side in ("left", "right"):
            x = x_mm.min() - 0.2 * mx if side == "left" else x_mm.max() + 0.2 * mx
            ax.text(x, centre[1], text, rotation=90, va="center", ha="right" if side == "left" else "left",
                    fontsize=8)
        else:
            y = y_mm.min() - 0.2 * my if side == "bottom" else y_mm.max() + 0.2 * my
            ax.text(centre[0], y, text, ha="center", va="top" if side == "bottom" else "bottom", fontsize=8)
    ax.set_xlim(x_mm.min() - mx, x_mm.max() + mx)
    ax.set_ylim(y_mm.min() - my, y_mm.max() + my)
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_title(f"{run.label}: t = {time_text(t, ' ')}, {len(broken)} broken springs (reference positions)",
                 fontsize=10)
    ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.2 * 3.9 / fig_h),
              ncol=len(handles) if fig_w >= 10 else 2, fontsize=8, frameon=False)
    fig.tight_layout()
    save_small_png(fig, target, dpi=150)
    plt.close(fig)
    print(f"wrote {target}")


PAPER_TIMES = [1.70e-3, 2.00e-3, 2.30e-3]  # the paper's Figs. 9-10


def default_times(runs):
    """The paper's times where every run lasts that long, else halfway, three
    quarters of the way and at the end of the shortest run."""
    ends = [(run_info.read_summary(r.dir) or {}).get("end_time") for r in runs]
    ends = [e for e in ends if e]
    if not ends or min(ends) >= PAPER_TIMES[-1]:
        return PAPER_TIMES
    return [f * min(ends) for f in (0.5, 0.75, 1.0)]


def main():
    args = sys.argv[1:]
    if len(args) < 2:
        sys.exit(__doc__)
    out = Path(args.pop(0))
    wall, times, runs = None, None, []
    while args:
        a = args.pop(0)
        if a == "--wall":
            wall = args.pop(0)
        elif a == "--times":
            times = []
            while args and not args[0].startswith("--"):
                times.append(float(args.pop(0)))
        else:
            path, _, prefix = a.partition("=")
            runs.append(Run(path, prefix))
    if not runs:
        sys.exit(__doc__)
    wall = wall or default_wall(runs)
    times = default_times(runs) if times is None else times
    out.mkdir(parents=True, exist_ok=True)
    reaction_plot(runs, wall, out / "fig8-reaction-and-breaks.png")
    for run in runs:
        if not times:
            continue
        lattice = Lattice(run)
        for t in times:
            crack_picture(run, lattice, t, out / f"cracks-{run.dir.name}-{time_text(t)}.png")


if __name__ == "__main__":
    main()
