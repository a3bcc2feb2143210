#!/usr/bin/python3
"""The notched three-point-bending beam (docs/benchmarks.md):
cases/notched-beam-3pb-fracture.toml (S/W = 4, a/W = 0.5, a sharp crack) on
the hex lattice (k1, brittle; and with linear softening springs of the given
strengths) and on random lattices of several seeds (triangle_springs,
nu = 0.2). For each run: the failure load P_max (the load wall's largest
reaction with no break in the 1 ms before it; and the raw maximum) against LEFM's P_c = K_IC B W^1.5 / (S f(a/W)), K_IC = sqrt(E G_F) (plane
stress), f the S/W = 4 factor of ASTM E399 (Tada, Paris & Irwin p. 2.14);
the load at the first break; how quasi-static the loading is (the largest
deviation of the load from a straight line before the first break, over P_c);
the crack path from breaks.csv (the height it reaches, its x spread about the
notch line, the breaks away from the ligament); the run time. And a figure:
load-deflection curves and the crack paths.

Usage: bench/fracture/notched_beam.py [--latdem build/bin/latdem] [--out results/notched-beam]
                                      [--spacing 0.0025] [--hex-spacings 0.0025,0.00125]
                                      [--seeds 1,2,3,4,5] [--softening 3e6,20e6]
                                      [--end-time 0.04] [--figure docs/figures/benchmark-notched-beam.png] [--figure-only]
One run at a time, one thread. On the 2-core VM (shared) a hex run took 10 s at
L = 2.5 mm (66 s at 1.25 mm), a softening run 45 s (170 s at 1.25 mm for 20 ms),
a random one 90 s: about 10 minutes for the defaults. The softening runs at
L = 1.25 mm of docs/benchmarks.md:
  bench/fracture/notched_beam.py --hex-spacings "" --seeds "" --spacing 0.00125 --end-time 0.02 \
      --out results/notched-beam-fine --figure ""
"""
import argparse
import json
import math
import subprocess
import sys
from pathlib import Path

from fracture_bench import mean_sd, read_breaks, read_csv, write_report

ROOT = Path(__file__).resolve().parents[2]
CASE = ROOT / "cases/notched-beam-3pb-fracture.toml"
LENGTH, HEIGHT, B = 0.45, 0.1, 0.05   # the case's beam, m
S, X_LOAD, A = 0.4, 0.225, 0.05       # span, load line, notch depth, m
E, G_F, VELOCITY = 30e9, 100.0, 0.01  # Pa, J/m^2, m/s (the load point's speed)
QUIET = 1e-3  # s: a failure load is read where no spring broke in this time before it: one period of the beam's first bending mode


def geometry_factor(alpha):
    """f(a/W) of K_I = P S / (B W^1.5) f(a/W) for S/W = 4 (ASTM E399; Tada, Paris & Irwin 2000, p. 2.14)."""
    return (3.0 * math.sqrt(alpha) * (1.99 - alpha * (1 - alpha) * (2.15 - 3.93 * alpha + 2.7 * alpha ** 2))
            / (2.0 * (1 + 2 * alpha) * (1 - alpha) ** 1.5))


def lefm_load(w, g=G_F):
    """P_c of the case's beam of depth w (plane stress: E' = E)."""
    return math.sqrt(E * g) * B * w ** 1.5 / (S * geometry_factor(A / w))


def hex_depth(spacing):
    """The hex lattice's top row on [plate]: floor(H / (L sqrt3/2)) + 1 rows from y = 0."""
    row = spacing * math.sqrt(3.0) / 2.0
    return math.floor(HEIGHT / row + 1e-9) * row


def crack_path(breaks, x_notch, w):
    """The broken springs above the notch tip within 50 mm of the notch line
    (the crack), and those elsewhere (at the supports or the load point)."""
    crack = [b for b in breaks if abs(b["x"] - x_notch) < 0.05 and b["y"] > A - 0.003]
    other = [b for b in breaks if b not in crack]
    res = {"crack_breaks": len(crack), "other_breaks": len(other),
           "other_where": sorted({f"x={b['x'] * 1e3:.0f} y={b['y'] * 1e3:.0f}" for b in other})[:6]}
    if not crack:
        res.update(top=float("nan"), spread=float("nan"), max_dev=float("nan"), bands=[])
        return res
    xs = [b["x"] for b in crack]
    mx = sum(xs) / len(xs)
    res["top"] = max(b["y"] for b in crack) / w
    res["spread"] = math.sqrt(sum((x - mx) ** 2 for x in xs) / len(xs))
    res["mean_dev"] = mx - x_notch
    res["max_dev"] = max(abs(x - x_notch) for x in xs)
    bands = []
    for k in range(5):   # the ligament in five bands of height: mean x offset from the notch line, mm
        lo, hi = A + k * (w - A) / 5, A + (k + 1) * (w - A) / 5
        sel = [b["x"] for b in crack if lo <= b["y"] < hi + (1e-9 if k == 4 else 0)]
        bands.append(round((sum(sel) / len(sel) - x_notch) * 1e3, 1) if sel else None)
    res["bands"] = bands
    return res


RANDOM_LAW = [None, "linear"]  # --random-tensile-strength, --random-softening (main sets them)


def run(latdem, out, end_time, spacing, seed=None, strength=None):
    lattice = "hex" if seed is None else "random"
    name = (f"hex-L{spacing * 1e3:g}mm" if seed is None else f"random{seed}-L{spacing * 1e3:g}mm")
    if strength:
        name += f"-soft{strength / 1e6:g}MPa"
    tensile, curve = RANDOM_LAW if seed is not None else (None, None)
    if tensile is not None:
        name += f"-{curve}-ft{tensile / 1e6:g}MPa"
    folder = out / name
    # The notch between node columns on the hex lattice (x = 225 mm is a node of every other row); on a random lattice at mid-span.
    x_notch = X_LOAD + spacing / 4 if seed is None else X_LOAD
    cmd = [latdem, "run", str(CASE), "-q", "--threads", "1", "--out", str(folder),
           "--set", f"lattice.spacing={spacing!r}", "--set", f"time.end_time={end_time!r}",
           "--set", f"defects[0].from=[{x_notch!r}, -0.001]", "--set", f"defects[0].to=[{x_notch!r}, {A!r}]",
           "--set", f"node_sets.load_point.segment.tolerance={spacing!r}"]
    if seed is not None:
        cmd += ["--set", "lattice.kind=random", "--set", f"lattice.seed={seed}", "--set", "springs.model=triangle_springs",
                "--set", "material.poisson_ratio=0.2"]
    if tensile is not None:
        # Softening triangle springs (docs/fracture.md): the material's f_t and G_F, the Rankine criterion.
        cmd += ["--set", f"fracture.softening={curve}", "--set", f"fracture.tensile_strength={tensile!r}"]
    if strength:
        cmd += ["--set", "fracture.softening=linear", "--set", f"fracture.strength={strength!r}"]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    summary = json.loads((folder / "summary.json").read_text())
    rows = read_csv(folder / "history.csv")
    t = [float(r["time"]) for r in rows]
    P = [float(r["load_Ry"]) for r in rows]
    nb = [float(r["broken_springs"]) for r in rows]
    w = hex_depth(spacing) if seed is None else HEIGHT
    pc = lefm_load(w)
    i = max(range(len(P)), key=lambda k: P[k])
    # The failure load: the largest load read where no spring broke in the QUIET seconds before it. A break sends
    # waves that reach the load point within 0.015 ms (50 mm at c_P) and set the beam ringing (its first bending
    # period is 1.0 ms): the raw maximum P[i] of a brittle run is such a spike, after its crack has started. (0.2 ms
    # was too short: on the hex lattice at L = 1.25 mm it let through a swing to 5713 N 0.8 ms after the first break.)
    last_break, quiet_ok = -1.0, []
    for k in range(len(t)):
        if k and nb[k] > nb[k - 1]:
            last_break = t[k]
        if last_break < 0 or t[k] - last_break > QUIET:
            quiet_ok.append(k)
    j = max(quiet_ok, key=lambda k: P[k])
    first = next((k for k in range(len(nb)) if nb[k] > nb[0]), None)
    # Quasi-static? The largest deviation of P from a least-squares line of P against t before the first break (or the peak),
    end = first if first is not None else i
    # Over the last 5 ms before it (softening: while the load is below half its peak, where the beam is still elastic).
    t_end = t[min(end, i)]
    soft = strength is not None or tensile is not None
    sel = [k for k in range(len(t)) if max(1e-3, t_end - 5e-3) <= t[k] < t_end and (not soft or P[k] < 0.5 * P[i])]
    ring = float("nan")
    stiffness = float("nan")
    if len(sel) > 10:
        mt = sum(t[k] for k in sel) / len(sel)
        mp = sum(P[k] for k in sel) / len(sel)
        slope = sum((t[k] - mt) * (P[k] - mp) for k in sel) / sum((t[k] - mt) ** 2 for k in sel)
        ring = max(abs(P[k] - (mp + slope * (t[k] - mt))) for k in sel) / pc
        stiffness = slope / VELOCITY
    breaks = read_breaks(folder)
    res = {"lattice": lattice, "seed": seed, "spacing": spacing, "strength": strength, "folder": str(folder),
           "tensile_strength": tensile, "curve": curve,
           "W": w, "x_notch": x_notch, "lefm": pc, "peak": P[j], "peak_deflection": VELOCITY * t[j], "raw_peak": P[i], "raw_peak_deflection": VELOCITY * t[i],
           "first_break": P[first] if first is not None else float("nan"),
           "first_break_deflection": VELOCITY * t[first] if first is not None else float("nan"),
           "ringing": ring, "stiffness": stiffness,
           "particles": summary["lattice"]["particles"], "broken": summary["fracture"]["broken_springs"],
           "seconds": summary["wall_time_s"], "end_time": end_time}
    res.update(crack_path(breaks, x_notch, w))
    return res


def law_cell(r):
    """The table's law column: σ0 of hex softening springs, f_t of softening triangle springs, or brittle."""
    if r.get("tensile_strength"):
        return f"f_t = {r['tensile_strength'] / 1e6:g} ({r['curve']})"
    return format(r["strength"] / 1e6, "g") if r["strength"] else "— (brittle)"


def label(r):
    s = "hex" if r["seed"] is None else f"random {r['seed']}"
    s += f", L = {r['spacing'] * 1e3:g} mm"
    if r["strength"]:
        s += f", softening σ0 = {r['strength'] / 1e6:g} MPa"
    return s


def figure(results, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    panels = [r for r in results if r["seed"] is None]
    rnd = [r for r in results if r["seed"] is not None]
    ncols = len(panels) + (1 if rnd else 0)
    fig = plt.figure(figsize=(max(10, 2.6 * ncols), 8.5))
    gs = fig.add_gridspec(2, ncols, height_ratios=[1.25, 1])
    ax = fig.add_subplot(gs[0, :])
    pc = lefm_load(HEIGHT)
    ax.axhline(pc / 1e3, color="k", lw=1, ls="--", label=f"LEFM P_c = {pc / 1e3:.2f} kN (W = 100 mm)")
    colours = [c for n, c in enumerate(plt.cm.tab10.colors) if n != 3]   # red is the random lattices'
    for n, r in enumerate(results):
        rows = read_csv(Path(r["folder"]) / "history.csv")
        d = [VELOCITY * float(x["time"]) * 1e6 for x in rows]
        p = [float(x["load_Ry"]) / 1e3 for x in rows]
        if r["seed"] is None:
            ax.plot(d, p, lw=1.0, color=colours[n % len(colours)], label=label(r), zorder=3)
            ax.plot([r["peak_deflection"] * 1e6], [r["peak"] / 1e3], "o", ms=5, mfc="none", color="k", zorder=4)
        else:
            ax.plot(d, p, lw=0.7, color="tab:red", alpha=0.6, label="random, L = 2.5 mm, seeds " +
                    ", ".join(str(x["seed"]) for x in rnd) if r is rnd[0] else None)
            ax.plot([r["peak_deflection"] * 1e6], [r["peak"] / 1e3], "o", ms=5, mfc="none", color="k", zorder=4,
                    label="P_max (no break in the 1 ms before)" if r is rnd[0] else None)
    ax.set_xlabel("load-point deflection (µm)")
    ax.set_ylabel("load P (kN)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="upper right")
    ax.set_title("Notched beam in three-point bending: S = 400 mm = 4W, a/W = 0.5, B = 50 mm, E = 30 GPa, "
                 f"G_F = {G_F:g} J/m², load point at {VELOCITY * 1e3:g} mm/s", fontsize=9)
    groups = [[r] for r in panels] + ([rnd] if rnd else [])
    sc = None
    for c, group in enumerate(groups):
        a2 = fig.add_subplot(gs[1, c])
        for k, r in enumerate(group):
            br = read_breaks(Path(r["folder"]))
            if not br:
                continue
            if len(group) == 1:
                sc = a2.scatter([float(b["x"]) * 1e3 for b in br], [float(b["y"]) * 1e3 for b in br],
                                c=[float(b["time"]) * 1e3 for b in br], s=4, cmap="viridis", vmin=0, vmax=r["end_time"] * 1e3)
            else:
                a2.scatter([float(b["x"]) * 1e3 for b in br], [float(b["y"]) * 1e3 for b in br], s=3,
                           color=colours[k % len(colours)], label=f"seed {r['seed']}")
        r = group[0]
        a2.plot([r["x_notch"] * 1e3] * 2, [0, A * 1e3], color="0.2", lw=2)          # the notch
        a2.plot([X_LOAD * 1e3], [r["W"] * 1e3], "v", color="k", ms=7)              # the load point
        a2.plot([125, 325, 325, 125, 125], [0, 0, r["W"] * 1e3, r["W"] * 1e3, 0], color="0.6", lw=0.8)
        a2.set_xlim(175, 275)
        a2.set_ylim(-2, 102)
        a2.set_aspect("equal")
        a2.tick_params(labelsize=6)
        a2.set_xlabel("x (mm)", fontsize=7)
        a2.set_title(("random, L = 2.5 mm,\n" + str(len(group)) + " seeds" if len(group) > 1 else label(r).replace(", soft", ",\nsoft")), fontsize=7)
        if len(group) > 1:
            a2.legend(fontsize=5, loc="lower left")
    if sc is not None:
        fig.colorbar(sc, ax=fig.axes[1:], label="time of breaking (ms)", shrink=0.6)
    fig.savefig(path, dpi=130)
    plt.close(fig)


def main(argv):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--latdem", default=str(ROOT / "build/bin/latdem"))
    p.add_argument("--out", default=str(ROOT / "results/notched-beam"))
    p.add_argument("--spacing", type=float, default=0.0025, help="random lattices' and softening runs' spacing, m")
    p.add_argument("--hex-spacings", default="0.0025,0.00125", help="brittle hex lattices' spacings, m")
    p.add_argument("--seeds", default="1,2,3,4,5")
    p.add_argument("--softening", default="3e6,20e6", help="hex lattice with linear softening springs of these strengths, Pa ('' for none)")
    p.add_argument("--random-tensile-strength", type=float, default=None,
                   help="f_t (Pa): the random lattices' triangle springs soften (fracture.softening) with this "
                        "tensile strength and the case's G_F; brittle without it")
    p.add_argument("--random-softening", default="linear", choices=["linear", "bilinear", "exponential"])
    p.add_argument("--end-time", type=float, default=0.04, help="s; the load point moves 0.01 m/s")
    p.add_argument("--figure", default=str(ROOT / "docs/figures/benchmark-notched-beam.png"))
    p.add_argument("--figure-only", action="store_true", help="redraw the figure from OUT/notched-beam.json, run nothing")
    args = p.parse_args(argv[1:])
    out = Path(args.out)
    if args.figure_only:
        figure(json.loads((out / "notched-beam.json").read_text()), args.figure)
        print(args.figure)
        return 0
    out.mkdir(parents=True, exist_ok=True)
    RANDOM_LAW[:] = [args.random_tensile_strength, args.random_softening]
    results = [run(args.latdem, out, args.end_time, float(L)) for L in args.hex_spacings.split(",") if L]
    results += [run(args.latdem, out, args.end_time, args.spacing, strength=float(s)) for s in args.softening.split(",") if s]
    results += [run(args.latdem, out, args.end_time, args.spacing, seed=int(s)) for s in args.seeds.split(",") if s]

    def f(v, scale=1.0, fmt=".2f"):
        return "—" if v is None or (isinstance(v, float) and math.isnan(v)) else format(v * scale, fmt)

    lines = [f"LEFM: f(0.5) = {geometry_factor(0.5):.4f} (S/W = 4), K_IC = √(E G_F) = {math.sqrt(E * G_F) / 1e6:.3f} MPa√m, "
             f"P_c = {lefm_load(HEIGHT):.0f} N at W = 100 mm", "",
             "| lattice | L (mm) | softening σ0 or f_t (MPa) | W (mm) | LEFM P_c (N) | P_max (N) | P_max / P_c | raw maximum (N) | at first break (N) | "
             "deflection at peak (µm) | ringing / P_c | crack top / W | crack x spread, max offset (mm) | mean x offset by fifth of the ligament, bottom to top (mm) | "
             "breaks: crack / elsewhere | run (s) |",
             "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---|---|---:|"]
    for r in results:
        which = "hex" if r["seed"] is None else f"random {r['seed']}"
        bands = ", ".join("—" if b is None else f"{b:+.1f}" for b in r["bands"])
        lines.append(f"| {which} | {r['spacing'] * 1e3:g} | {law_cell(r)} | "
                     f"{r['W'] * 1e3:.1f} | {r['lefm']:.0f} | {r['peak']:.0f} | {r['peak'] / r['lefm']:.3f} | {r['raw_peak']:.0f} | {f(r['first_break'], 1, '.0f')} | "
                     f"{r['peak_deflection'] * 1e6:.1f} | {f(r['ringing'], 1, '.3f')} | {f(r['top'])} | "
                     f"{f(r['spread'], 1e3, '.1f')}, {f(r['max_dev'], 1e3, '.1f')} | {bands} | "
                     f"{r['crack_breaks']} / {r['other_breaks']} | {r['seconds']:.1f} |")
    lines.append("")
    lines.append(f"P_max: the largest load with no break in the {QUIET * 1e3:g} ms before it (the raw maximum of a brittle run is a spike "
                 "from the waves of its first breaks); deflection: the load point's; ringing: the largest deviation of the load "
                 "from a straight line over the 5 ms before the first break, over P_c.")
    lines.append("")
    rnd = [r for r in results if r["seed"] is not None]
    if rnd:
        m, s, _ = mean_sd([r["peak"] / r["lefm"] for r in rnd])
        mp, sp, _ = mean_sd([r["peak"] for r in rnd])
        mr, sr, _ = mean_sd([r["raw_peak"] / r["lefm"] for r in rnd])
        mf, sf, _ = mean_sd([r["first_break"] / r["lefm"] for r in rnd])
        law = ("brittle" if rnd[0]["tensile_strength"] is None else
               f"softening triangle springs, {rnd[0]['curve']}, f_t = {rnd[0]['tensile_strength'] / 1e6:g} MPa, G_F = {G_F:g} J/m²")
        lines.append(f"random lattices ({law}), {len(rnd)} seeds: P_max = {mp:.0f} ± {sp:.0f} N, P_max / P_c = {m:.3f} ± {s:.3f} (mean ± standard deviation); "
                     f"raw maximum / P_c = {mr:.3f} ± {sr:.3f}; first break / P_c = {mf:.3f} ± {sf:.3f}")
    for r in results:
        if r["other_breaks"]:
            lines.append(f"{label(r)}: breaks away from the ligament at (mm) {', '.join(r['other_where'])}")
    text = "\n".join(lines) + "\n"
    write_report(out, "notched-beam", text, results)
    if args.figure:
        figure(results, args.figure)
        print(args.figure)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
