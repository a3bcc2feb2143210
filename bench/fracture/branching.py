#!/usr/bin/python3
"""Dynamic crack branching in soda-lime glass (docs/benchmarks.md):
cases/crack-branching-glass.toml (Ha & Bobaru 2010) on the hex lattice (the
pre-crack along a row) and on random lattices of several seeds. For each run:
whether the crack branches (summary.json's branch events, and a fork in the
broken springs: two arms at least --gap apart in y over --persist mm of x),
where and when the fork is, the speed of the crack front before it against
the Rayleigh speed c_R, the peak speed (the tracker's, and the front's over
2 us windows) and whether any exceeds c_R; and a figure of the crack paths.

Usage: bench/fracture/branching.py [--latdem build/bin/latdem] [--out results/branching]
                                   [--seeds 1,2,3,4,5] [--sigma 2e6] [--spacing 0.00025]
                                   [--figure docs/figures/benchmark-branching.png]
One run takes about 6 s (hex) and 25 s (random) on one core of the 2-core VM
of docs/performance.md; runs go one at a time, one thread each.
"""
import argparse
import json
import math
import subprocess
import sys
from pathlib import Path

from fracture_bench import crack_row_y, mean_sd, read_breaks, write_report

ROOT = Path(__file__).resolve().parents[2]
CASE = ROOT / "cases/crack-branching-glass.toml"
H = 0.040      # plate height, m
TIP0 = 0.050   # the pre-crack's tip, m


def fork(breaks, gap, persist, width=0.001):
    """The first x (m) from which the broken springs ahead of the pre-crack
    lie in two or more clusters of y, at least `gap` apart, with 2 or more
    breaks each, in every `width` column over `persist` of x; and the time
    the front first reached that column. None if there is no such fork."""
    cols = {}
    for b in breaks:
        if b["x"] > TIP0:
            cols.setdefault(int((b["x"] - TIP0) / width), []).append(b)

    def split(col):
        ys = sorted(b["y"] for b in cols.get(col, []))
        groups, cur = [], []
        for y in ys:
            if cur and y - cur[-1] > gap:
                groups.append(cur)
                cur = []
            cur.append(y)
        if cur:
            groups.append(cur)
        return sum(1 for g in groups if len(g) >= 2) >= 2

    n = int(round(persist / width))
    for c in sorted(cols):
        if all(split(c + k) for k in range(n)):
            return TIP0 + c * width, min(b["time"] for b in cols[c])
    return None


def front(breaks):
    """The crack front: the largest x of the breaks so far, against time."""
    pts, xmax = [], TIP0
    for b in sorted(breaks, key=lambda b: b["time"]):
        if b["x"] > xmax:
            xmax = b["x"]
            pts.append((b["time"], xmax))
    return pts


def slope(pts):
    n = len(pts)
    mt = sum(t for t, _ in pts) / n
    mx = sum(x for _, x in pts) / n
    d = sum((t - mt) ** 2 for t, _ in pts)
    return sum((t - mt) * (x - mx) for t, x in pts) / d if d > 0 else float("nan")


def peak_front_speed(pts, window=2e-6, t_end=math.inf):
    """The steepest least-squares slope of the front over windows of `window` s that end by t_end."""
    best = 0.0
    for i in range(len(pts)):
        if pts[i][0] + window > t_end:
            break
        w = [p for p in pts[i:] if p[0] - pts[i][0] <= window]
        if len(w) >= 4 and w[-1][0] - w[0][0] > 0.5 * window:
            best = max(best, slope(w))
    return best


RANDOM_LAW = [None, "linear"]  # --random-tensile-strength, --random-softening (main sets them)


def run(latdem, out, spacing, sigma, gap, persist, seed=None):
    name = ("hex" if seed is None else f"random{seed}") + f"-L{spacing * 1e3:g}mm-s{sigma / 1e6:g}MPa"
    if seed is not None and RANDOM_LAW[0] is not None:
        name += f"-{RANDOM_LAW[1]}-ft{RANDOM_LAW[0] / 1e6:g}MPa"
    folder = out / name
    y = crack_row_y(spacing, H) if seed is None else 0.5 * H
    cmd = [latdem, "run", str(CASE), "-q", "--threads", "1", "--out", str(folder),
           "--set", f"lattice.spacing={spacing!r}",
           "--set", f"defects[0].from=[-0.001, {y!r}]", "--set", f"defects[0].to=[{TIP0!r}, {y!r}]",
           "--set", f"loads[0].traction=[0.0, {sigma!r}]", "--set", f"loads[1].traction=[0.0, {-sigma!r}]"]
    if seed is not None:
        cmd += ["--set", "lattice.kind=random", "--set", f"lattice.seed={seed}"]
        tensile, curve = RANDOM_LAW
        if tensile is not None:
            # Softening triangle springs (docs/fracture.md): the material's f_t and G_F, the Rankine criterion.
            cmd += ["--set", f"fracture.softening={curve}", "--set", f"fracture.tensile_strength={tensile!r}"]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    summary = json.loads((folder / "summary.json").read_text())
    cr = summary["fracture"]["cracks"]
    breaks = read_breaks(folder)
    breaks = [b for b in breaks if b["time"] > 0.0]
    pts = front(breaks)
    f = fork(breaks, gap, persist)
    t0 = pts[0][0] if pts else float("nan")
    before = [p for p in pts if f is None or p[0] <= f[1]]
    mean_before = (before[-1][1] - TIP0) / (before[-1][0] - t0) if len(before) >= 2 else float("nan")
    return {"lattice": "hex" if seed is None else "random", "seed": seed, "spacing": spacing, "sigma": sigma,
            "folder": str(folder), "particles": summary["lattice"]["particles"], "broken": summary["fracture"]["broken_springs"],
            "branch_events": len(cr["branches"]), "first_branch_event": cr["branches"][0] if cr["branches"] else None,
            "fork_x": f[0] if f else None, "fork_time": f[1] if f else None, "start_time": t0,
            "mean_speed_before_fork": mean_before, "peak_front_speed": peak_front_speed(pts),
            "peak_front_speed_before_fork": peak_front_speed(pts, t_end=f[1] if f else math.inf),
            "tracker_peak_speed": cr["peak_crack_speed"], "c_R": cr["rayleigh_speed"], "c_S": cr["shear_wave_speed"],
            "seconds": summary["wall_time_s"]}


def figure(results, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    n = len(results)
    cols = 2
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(11, 2.4 * rows + 0.6), squeeze=False)
    for ax, r in zip(axes.flat, results):
        br = read_breaks(Path(r["folder"]))
        t = [float(b["time"]) * 1e6 for b in br]
        sc = ax.scatter([float(b["x"]) * 1e3 for b in br], [float(b["y"]) * 1e3 for b in br], c=t, s=0.6, cmap="viridis",
                        vmin=0, vmax=50, linewidths=0)
        if r["fork_x"] is not None:
            ax.axvline(r["fork_x"] * 1e3, color="tab:red", lw=0.8, ls="--")
        label = "hex, angle 0" if r["seed"] is None else f"random, seed {r['seed']}"
        fx = "no fork" if r["fork_x"] is None else f"fork x = {r['fork_x'] * 1e3:.0f} mm at {r['fork_time'] * 1e6:.1f} µs"
        ax.set_title(f"{label}: {fx}; front {r['mean_speed_before_fork']:.0f} m/s = "
                     f"{r['mean_speed_before_fork'] / r['c_R']:.2f} c_R before it", fontsize=8)
        ax.set_xlim(0, 100)
        ax.set_ylim(0, 40)
        ax.set_aspect("equal")
        ax.tick_params(labelsize=7)
    for ax in list(axes.flat)[n:]:
        ax.axis("off")
    fig.colorbar(sc, ax=axes.ravel().tolist(), label="time of breaking (µs)", shrink=0.6)
    s = results[0]
    fig.suptitle(f"Crack branching, soda-lime glass, σ = {s['sigma'] / 1e6:g} MPa, G_0 = 3.8 J/m², "
                 f"L = {s['spacing'] * 1e3:g} mm, triangle_springs ν = 0.22 (x, y in mm; dashed: the fork)", fontsize=9)
    fig.savefig(path, dpi=130)
    plt.close(fig)


def main(argv):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--latdem", default=str(ROOT / "build/bin/latdem"))
    p.add_argument("--out", default=str(ROOT / "results/branching"))
    p.add_argument("--seeds", default="1,2,3,4,5")
    p.add_argument("--random-tensile-strength", type=float, default=None,
                   help="f_t (Pa): the random lattices' triangle springs soften (fracture.softening) with this "
                        "tensile strength and the case's G_F; brittle without it")
    p.add_argument("--random-softening", default="linear", choices=["linear", "bilinear", "exponential"])
    p.add_argument("--sigma", type=float, default=2e6, help="the traction on the top and bottom edges, Pa")
    p.add_argument("--spacing", type=float, default=0.00025)
    p.add_argument("--gap", type=float, default=0.0015, help="a fork's arms are this far apart in y (m)")
    p.add_argument("--persist", type=float, default=0.005, help="... over this much of x (m)")
    p.add_argument("--no-hex", action="store_true", help="the random lattices alone")
    p.add_argument("--figure", default=str(ROOT / "docs/figures/benchmark-branching.png"))
    args = p.parse_args(argv[1:])
    RANDOM_LAW[:] = [args.random_tensile_strength, args.random_softening]
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    seeds = [int(s) for s in args.seeds.split(",") if s]
    results = [] if args.no_hex else [run(args.latdem, out, args.spacing, args.sigma, args.gap, args.persist)]
    results += [run(args.latdem, out, args.spacing, args.sigma, args.gap, args.persist, s) for s in seeds]

    def f(v, scale=1.0, fmt=".1f"):
        return "—" if v is None or (isinstance(v, float) and math.isnan(v)) else format(v * scale, fmt)

    c_r = results[0]["c_R"]
    lines = [f"σ = {args.sigma / 1e6:g} MPa, L = {args.spacing * 1e3:g} mm, c_R = {c_r:.0f} m/s, c_S = {results[0]['c_S']:.0f} m/s", "",
             "| lattice | seed | particles | branch events | fork x (mm) | fork t (µs) | crack starts (µs) | front speed before fork (m/s) | / c_R | "
             "peak front speed before fork (m/s) | peak front speed, whole run (m/s) | tracker's peak tip speed (m/s) | run (s) |",
             "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in results:
        lines.append(f"| {r['lattice']} | {r['seed'] or '—'} | {r['particles']} | {r['branch_events']} | {f(r['fork_x'], 1e3)} | "
                     f"{f(r['fork_time'], 1e6)} | {f(r['start_time'], 1e6)} | {f(r['mean_speed_before_fork'], 1, '.0f')} | "
                     f"{f(r['mean_speed_before_fork'] / c_r, 1, '.3f')} | {f(r['peak_front_speed_before_fork'], 1, '.0f')} | "
                     f"{f(r['peak_front_speed'], 1, '.0f')} | {f(r['tracker_peak_speed'], 1, '.0f')} | {r['seconds']:.1f} |")
    rnd = [r for r in results if r["seed"] is not None]
    if rnd:
        lines.append("")
        for key, scale, unit in (("fork_x", 1e3, "mm"), ("fork_time", 1e6, "µs"), ("mean_speed_before_fork", 1, "m/s")):
            m, s, k = mean_sd([r[key] for r in rnd])
            lines.append(f"random lattices, {key}: {m * scale:.2f} ± {s * scale:.2f} {unit} ({k} of {len(rnd)} seeds)")
        m, s, k = mean_sd([r["mean_speed_before_fork"] / c_r for r in rnd])
        lines.append(f"random lattices, front speed before the fork / c_R: {m:.3f} ± {s:.3f}")
    # A speed not measured (None: no tip ran long enough, no front reached 4 spacings) is none above c_R.
    over = [r for r in results
            if any(v is not None and v > c_r for v in (r["peak_front_speed"], r["tracker_peak_speed"]))]
    lines.append(f"runs with a speed above c_R: {len(over)} of {len(results)}")
    text = "\n".join(lines) + "\n"
    tag = f"s{args.sigma / 1e6:g}MPa" + ("" if args.random_tensile_strength is None else
                                         f"-{args.random_softening}-ft{args.random_tensile_strength / 1e6:g}MPa")
    write_report(out, f"branching-{tag}", text, results)
    if args.figure:
        figure(results, args.figure)
        print(args.figure)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
