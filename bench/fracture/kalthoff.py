#!/usr/bin/python3
"""The Kalthoff-Winkler test (docs/benchmarks.md): cases/kalthoff-winkler.toml
on the hex lattice turned to several angles and on random lattices of several
seeds. For each run and each notch: the angle of the crack that leaves the
notch tip, measured from the notch's direction (+x, the impact direction),
from the broken springs (breaks.csv) within --radius of the tip: the
principal direction of their midpoints, pointing away from the tip. The
experiment (Kalthoff & Winkler 1988) gives about 70 degrees. Also the time
the first spring at the tip breaks, and a figure of the crack paths.

Usage: bench/fracture/kalthoff.py [--latdem build/bin/latdem] [--out results/kalthoff]
                                  [--angles 0,15,30] [--seeds 1,2,3,4,5]
                                  [--fracture-energy 22130] [--spacing 0.0005]
                                  [--figure docs/figures/benchmark-kalthoff.png]
A run takes about 11 s (hex) and 45 s (random) on one core of the 2-core VM
of docs/performance.md; runs go one at a time, one thread each.
"""
import argparse
import json
import math
import subprocess
import sys
from pathlib import Path

from fracture_bench import mean_sd, read_breaks, write_report

ROOT = Path(__file__).resolve().parents[2]
CASE = ROOT / "cases/kalthoff-winkler.toml"
TIPS = {"upper": (0.050, 0.025), "lower": (0.050, -0.025)}  # the notch tips' centres, m
HALF_WIDTH = 0.00075  # the notch's half width, m
EXPERIMENT = 70.0     # degrees


def crack_angle(breaks, tip, side, radius):
    """Angle (degrees from +x) of the broken springs' midpoints within radius
    of the notch tip, on the far side of the notch from the impact zone; the
    first break time there; how many breaks were used."""
    x0, y0 = tip
    pts = [b for b in breaks
           if side * (b["y"] - y0) > -HALF_WIDTH and b["x"] > x0 - 0.002 and math.hypot(b["x"] - x0, b["y"] - y0) <= radius]
    if len(pts) < 5:
        return float("nan"), float("nan"), len(pts)
    mx = sum(b["x"] for b in pts) / len(pts)
    my = sum(b["y"] for b in pts) / len(pts)
    sxx = sum((b["x"] - mx) ** 2 for b in pts)
    syy = sum((b["y"] - my) ** 2 for b in pts)
    sxy = sum((b["x"] - mx) * (b["y"] - my) for b in pts)
    phi = 0.5 * math.atan2(2 * sxy, sxx - syy)  # the principal direction
    dx, dy = math.cos(phi), math.sin(phi)
    if dx * (mx - x0) + dy * (my - y0) < 0:  # point away from the tip
        dx, dy = -dx, -dy
    angle = math.degrees(math.atan2(side * dy, dx))  # from +x, toward the side away from the centre line
    return angle, min(b["time"] for b in pts), len(pts)


RANDOM_LAW = [None, "linear"]  # --random-tensile-strength, --random-softening (main sets them)


def run(latdem, out, spacing, g0, radius, angle=None, seed=None):
    name = (f"hex{angle:g}" if seed is None else f"random{seed}") + f"-L{spacing * 1e3:g}mm-G{g0:g}"
    if seed is not None and RANDOM_LAW[0] is not None:
        name += f"-{RANDOM_LAW[1]}-ft{RANDOM_LAW[0] / 1e6:g}MPa"
    folder = out / name
    cmd = [latdem, "run", str(CASE), "-q", "--threads", "1", "--out", str(folder),
           "--set", f"lattice.spacing={spacing!r}", "--set", f"fracture.fracture_energy={g0!r}",
           "--set", f"node_sets.impact.segment.tolerance={spacing!r}"]
    if seed is None:
        # A node on the axis of symmetry y = 0: at 0 degrees the lattice is then mirror symmetric about it.
        cmd += ["--set", f"lattice.angle={angle!r}", "--set", "lattice.origin=[0.0, 0.0]"]
    else:
        cmd += ["--set", "lattice.kind=random", "--set", f"lattice.seed={seed}"]
        tensile, curve = RANDOM_LAW
        if tensile is not None:
            # Softening triangle springs (docs/fracture.md): the material's f_t and G_F, the Rankine criterion.
            cmd += ["--set", f"fracture.softening={curve}", "--set", f"fracture.tensile_strength={tensile!r}"]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    summary = json.loads((folder / "summary.json").read_text())
    breaks = read_breaks(folder)
    res = {"lattice": "hex" if seed is None else "random", "angle": angle, "seed": seed, "spacing": spacing, "G0": g0,
           "folder": str(folder), "particles": summary["lattice"]["particles"], "broken": summary["fracture"]["broken_springs"],
           "peak_tension_ratio": summary["fracture"]["peak_tension"]["ratio_to_capacity"],
           "seconds": summary["wall_time_s"]}
    cr = summary["fracture"].get("cracks") or {}
    res["peak_crack_speed"] = cr.get("peak_crack_speed")
    res["c_R"] = cr.get("rayleigh_speed")
    for key, tip in TIPS.items():
        a, t, n = crack_angle(breaks, tip, 1 if key == "upper" else -1, radius)
        res[f"{key}_angle"], res[f"{key}_start"], res[f"{key}_breaks"] = a, t, n
    return res


def figure(results, path, radius):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    n = len(results)
    cols = min(4, n)
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(3.0 * cols, 5.4 * rows + 0.5), squeeze=False)
    sc = None
    for ax, r in zip(axes.flat, results):
        br = read_breaks(Path(r["folder"]))
        if br:
            sc = ax.scatter([float(b["x"]) * 1e3 for b in br], [float(b["y"]) * 1e3 for b in br],
                            c=[float(b["time"]) * 1e6 for b in br], s=0.5, cmap="viridis", vmin=0, vmax=90, linewidths=0)
        for side in (1, -1):
            ax.plot([-1, 50], [25 * side, 25 * side], color="0.3", lw=1.5)  # the notches
            a = math.radians(EXPERIMENT)
            ax.plot([50, 50 + 40 * math.cos(a)], [25 * side, 25 * side + side * 40 * math.sin(a)], color="tab:red", lw=0.7, ls="--")
        label = f"hex {r['angle']:g}°" if r["seed"] is None else f"random, seed {r['seed']}"
        ax.set_title(f"{label}: {r['upper_angle']:.0f}° / {r['lower_angle']:.0f}°", fontsize=8)
        ax.set_xlim(0, 100)
        ax.set_ylim(-100, 100)
        ax.set_aspect("equal")
        ax.tick_params(labelsize=6)
    for ax in list(axes.flat)[n:]:
        ax.axis("off")
    if sc is not None:
        fig.colorbar(sc, ax=axes.ravel().tolist(), label="time of breaking (µs)", shrink=0.5)
    s = results[0]
    fig.suptitle(f"Kalthoff–Winkler, 16 m/s on the impact zone, G_0 = {s['G0']:g} J/m², L = {s['spacing'] * 1e3:g} mm; "
                 f"crack angle (upper / lower notch) within {radius * 1e3:g} mm of the tip; dashed: 70°", fontsize=8)
    fig.savefig(path, dpi=130)
    plt.close(fig)


def main(argv):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--latdem", default=str(ROOT / "build/bin/latdem"))
    p.add_argument("--out", default=str(ROOT / "results/kalthoff"))
    p.add_argument("--angles", default="0,15,30", help="hex lattice angles, degrees")
    p.add_argument("--seeds", default="1,2,3,4,5")
    p.add_argument("--random-tensile-strength", type=float, default=None,
                   help="f_t (Pa): the random lattices' triangle springs soften (fracture.softening) with this "
                        "tensile strength and the case's G_F; brittle without it")
    p.add_argument("--random-softening", default="linear", choices=["linear", "bilinear", "exponential"])
    p.add_argument("--fracture-energy", type=float, default=22130.0, help="G_0, J/m^2")
    p.add_argument("--spacing", type=float, default=0.0005)
    p.add_argument("--radius", type=float, default=0.020, help="measure the angle within this distance of the tip (m)")
    p.add_argument("--figure", default=str(ROOT / "docs/figures/benchmark-kalthoff.png"))
    args = p.parse_args(argv[1:])
    RANDOM_LAW[:] = [args.random_tensile_strength, args.random_softening]
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    angles = [float(a) for a in args.angles.split(",") if a]
    seeds = [int(s) for s in args.seeds.split(",") if s]
    results = [run(args.latdem, out, args.spacing, args.fracture_energy, args.radius, angle=a) for a in angles]
    results += [run(args.latdem, out, args.spacing, args.fracture_energy, args.radius, seed=s) for s in seeds]

    def f(v, scale=1.0, fmt=".1f"):
        return "—" if v is None or (isinstance(v, float) and math.isnan(v)) else format(v * scale, fmt)

    lines = [f"G_0 = {args.fracture_energy:g} J/m², L = {args.spacing * 1e3:g} mm, angle within {args.radius * 1e3:g} mm of the notch tip", "",
             "| lattice | angle / seed | particles | broken springs | peak tension / capacity | upper crack (°) | lower crack (°) | "
             "first break at upper / lower tip (µs) | peak tip speed (m/s) | run (s) |",
             "|---|---:|---:|---:|---:|---:|---:|---|---:|---:|"]
    for r in results:
        which = f"{r['angle']:g}°" if r["seed"] is None else str(r["seed"])
        lines.append(f"| {r['lattice']} | {which} | {r['particles']} | {r['broken']} | {r['peak_tension_ratio']:.3f} | "
                     f"{f(r['upper_angle'])} | {f(r['lower_angle'])} | {f(r['upper_start'], 1e6)} / {f(r['lower_start'], 1e6)} | "
                     f"{f(r['peak_crack_speed'], 1, '.0f')} | {r['seconds']:.1f} |")
    lines.append("")
    hexes = [r for r in results if r["seed"] is None]
    rnd = [r for r in results if r["seed"] is not None]
    for label, group in (("hex lattices", hexes), ("random lattices", rnd)):
        if group:
            m, s, k = mean_sd([r[f"{side}_angle"] for r in group for side in TIPS])
            lines.append(f"{label}: crack angle {m:.1f} ± {s:.1f}° over {k} notch tips (experiment ≈ {EXPERIMENT:g}°)")
    text = "\n".join(lines) + "\n"
    tag = f"G{args.fracture_energy:g}" + ("" if args.random_tensile_strength is None else
                                          f"-{args.random_softening}-ft{args.random_tensile_strength / 1e6:g}MPa")
    write_report(out, f"kalthoff-{tag}", text, results)
    if args.figure:
        figure(results, args.figure, args.radius)
        print(args.figure)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
