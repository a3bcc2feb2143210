#!/usr/bin/python3
"""The notched beam's size effect (docs/benchmarks.md, "Size effect"):
cases/notched-beam-3pb-fracture.toml scaled to depths W = 50 ... 400 mm (1:8;
span 4W, length 4.5W, notch W/2, supports and load over 0.04W, thickness
50 mm at every size), on random lattices of one spacing L for all sizes
(the lattice is the material's), softening triangle_springs of one
calibration (E = 30 GPa, nu = 0.2, f_t = 3 MPa, G_F = 100 J/m^2, Rankine),
solved by sequentially linear analysis (solver = "static", Rots'
saw-tooth of --teeth teeth) until the load falls to 0.3 of its peak.

For each run: the peak load P_max and the nominal strength sigma_N =
P_max / (B W); then Bazant's size-effect law sigma_N = B_s f_t / sqrt(1 +
W / W0) fitted by least squares to 1 / sigma_N^2 = (1 + W / W0) / (B_s
f_t)^2 over the sizes' mean, and each size against LEFM's P_c = K_IC B
W^1.5 / (S f(a/W)), K_IC = sqrt(E G_F) (plane stress). A figure: log
sigma_N against log W with the fit, its asymptotes (strength, and LEFM's
slope -1/2) and LEFM's line.

Usage: bench/fracture/size_effect.py [--latdem build/bin/latdem] [--out results/size-effect]
                                     [--depths 0.05,0.1,0.2,0.4] [--seeds 1,2,3] [--spacing 0.0025]
                                     [--teeth 20] [--curve linear]
                                     [--figure docs/figures/benchmark-size-effect.png] [--figure-only]
One run at a time, one thread.
"""
import argparse
import json
import math
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from fracture_bench import mean_sd, read_csv, read_breaks, write_report  # noqa: E402
from notched_beam import geometry_factor  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
CASE = ROOT / "cases/notched-beam-3pb-fracture.toml"
B = 0.05                                   # thickness, m (every size)
E, NU, F_T, G_F = 30e9, 0.2, 3e6, 100.0    # the one calibration: Pa, -, Pa, J/m^2


def lefm_load(w):
    """P_c of the beam of depth w (S = 4w, a = w/2; plane stress: E' = E)."""
    return math.sqrt(E * G_F) * B * w ** 1.5 / (4.0 * w * geometry_factor(0.5))


def run(latdem, out, w, seed, spacing, teeth, curve):
    folder = out / f"W{w * 1e3:g}mm-seed{seed}-L{spacing * 1e3:g}mm-{curve}-teeth{teeth}"
    x_load, half = 2.25 * w, 0.02 * w
    supports = {"left_support": 0.25 * w, "right_support": 4.25 * w}
    cmd = [latdem, "run", str(CASE), "-q", "--threads", "1", "--out", str(folder),
           "--set", "solver=static", "--set", "time.damping=0", "--set", "stop.load_fraction=0.3",
           "--set", f"plate.length={4.5 * w!r}", "--set", f"plate.height={w!r}",
           "--set", "lattice.kind=random", "--set", f"lattice.seed={seed}", "--set", f"lattice.spacing={spacing!r}",
           "--set", "springs.model=triangle_springs", "--set", f"material.poisson_ratio={NU!r}",
           "--set", f"fracture.softening={curve}", "--set", f"fracture.tensile_strength={F_T!r}",
           "--set", f"fracture.fracture_energy={G_F!r}", "--set", f"fracture.teeth={teeth}",
           "--set", f"defects[0].from=[{x_load!r}, -0.001]", "--set", f"defects[0].to=[{x_load!r}, {0.5 * w!r}]",
           "--set", f"node_sets.load_point.segment.from=[{x_load - half!r}, {w!r}]",
           "--set", f"node_sets.load_point.segment.to=[{x_load + half!r}, {w!r}]",
           "--set", f"node_sets.load_point.segment.tolerance={spacing!r}"]
    for name, x in supports.items():
        cmd += ["--set", f"node_sets.{name}.segment.from=[{x - half!r}, 0.0]",
                "--set", f"node_sets.{name}.segment.to=[{x + half!r}, 0.0]"]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    summary = json.loads((folder / "summary.json").read_text())
    rows = read_csv(folder / "history.csv")
    P = [float(r["load_Ry"]) for r in rows]
    i = max(range(len(P)), key=lambda k: P[k])
    breaks = read_breaks(folder)
    crack = [b for b in breaks if abs(b["x"] - x_load) < 0.5 * w and b["y"] > 0.45 * w]
    xs = [b["x"] for b in crack]
    mx = sum(xs) / len(xs) if xs else float("nan")
    return {"W": w, "seed": seed, "spacing": spacing, "teeth": teeth, "curve": curve, "folder": str(folder),
            "peak": P[i], "sigma_N": P[i] / (B * w), "lefm": lefm_load(w), "peak_over_lefm": P[i] / lefm_load(w),
            "events": len(rows) - 1, "peak_event": i, "particles": summary["lattice"]["particles"],
            "broken": summary["fracture"]["broken_springs"], "seconds": summary["wall_time_s"],
            "crack_top": max((b["y"] for b in crack), default=float("nan")) / w,
            "crack_mean_dx_over_W": (mx - x_load) / w,
            "crack_spread_over_W": math.sqrt(sum((x - mx) ** 2 for x in xs) / len(xs)) / w if xs else float("nan")}


def bazant_fit(sizes, sigmas):
    """Least squares of 1/sigma^2 = a + b W: B_s f_t = 1/sqrt(a), W0 = a / b."""
    y = [1.0 / s ** 2 for s in sigmas]
    n = len(sizes)
    mw, my = sum(sizes) / n, sum(y) / n
    b = sum((w - mw) * (v - my) for w, v in zip(sizes, y)) / sum((w - mw) ** 2 for w in sizes)
    a = my - b * mw
    return 1.0 / math.sqrt(a), a / b


def figure(results, fit, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    ws = sorted({r["W"] for r in results})
    for r in results:
        ax.plot(r["W"] * 1e3, r["sigma_N"] / 1e6, "o", ms=4, mfc="none", color="tab:red")
    means = [mean_sd([r["sigma_N"] for r in results if r["W"] == w])[0] for w in ws]
    ax.plot([w * 1e3 for w in ws], [m / 1e6 for m in means], "s", color="k", ms=5, label="SLA, mean over seeds")
    strength, w0 = fit
    grid = [ws[0] * 0.5 * (ws[-1] * 4 / (ws[0] * 0.5)) ** (k / 100) for k in range(101)]
    ax.plot([w * 1e3 for w in grid], [strength / math.sqrt(1 + w / w0) / 1e6 for w in grid], "-", color="tab:blue",
            label=f"Bažant: σ_N = {strength / 1e6:.2f} MPa / √(1 + W / {w0 * 1e3:.0f} mm)")
    ax.plot([w * 1e3 for w in grid], [lefm_load(w) / (B * w) / 1e6 for w in grid], "--", color="0.3",
            label="LEFM, K_IC = √(E G_F)")
    ax.axhline(strength / 1e6, color="tab:blue", lw=0.7, ls=":")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("beam depth W (mm)")
    ax.set_ylabel("nominal strength σ_N = P_max / (B W) (MPa)")
    ax.set_title(f"Notched beams, S/W = 4, a/W = 0.5: random lattice L = {results[0]['spacing'] * 1e3:g} mm,\n"
                 f"f_t = {F_T / 1e6:g} MPa, G_F = {G_F:g} J/m² ({results[0]['curve']}), SLA with "
                 f"{results[0]['teeth']} teeth", fontsize=8)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def main(argv):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--latdem", default=str(ROOT / "build/bin/latdem"))
    p.add_argument("--out", default=str(ROOT / "results/size-effect"))
    p.add_argument("--depths", default="0.05,0.1,0.2,0.4", help="W, m")
    p.add_argument("--seeds", default="1,2,3")
    p.add_argument("--spacing", type=float, default=0.0025, help="L, m (every size)")
    p.add_argument("--teeth", type=int, default=20)
    p.add_argument("--curve", default="linear", choices=["linear", "bilinear", "exponential"])
    p.add_argument("--figure", default=str(ROOT / "docs/figures/benchmark-size-effect.png"))
    p.add_argument("--figure-only", action="store_true", help="redraw from OUT/size-effect.json, run nothing")
    a = p.parse_args(argv)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    if a.figure_only:
        results = json.loads((out / "size-effect.json").read_text())
    else:
        results = []
        for w in [float(x) for x in a.depths.split(",")]:
            for seed in [int(s) for s in a.seeds.split(",") if s]:
                results.append(run(a.latdem, out, w, seed, a.spacing, a.teeth, a.curve))
                print(json.dumps(results[-1]), file=sys.stderr)
    ws = sorted({r["W"] for r in results})
    means = {w: mean_sd([r["sigma_N"] for r in results if r["W"] == w]) for w in ws}
    fit = bazant_fit(ws, [means[w][0] for w in ws]) if len(ws) >= 2 else (float("nan"), float("nan"))
    lines = ["| W (mm) | particles | seeds | P_max (N) | σ_N (MPa) | Bažant's fit (MPa) | P_max / P_LEFM | events | s a run |",
             "|---|---|---|---|---|---|---|---|---|"]
    for w in ws:
        rs = [r for r in results if r["W"] == w]
        pm, ps, n = mean_sd([r["peak"] for r in rs])
        sm, ss, _ = means[w]
        lm, ls, _ = mean_sd([r["peak_over_lefm"] for r in rs])
        lines.append(f"| {w * 1e3:g} | {rs[0]['particles']} | {n} | {pm:.0f} ± {ps:.0f} | {sm / 1e6:.3f} ± {ss / 1e6:.3f} "
                     f"| {fit[0] / math.sqrt(1 + w / fit[1]) / 1e6:.3f} | {lm:.3f} ± {ls:.3f} "
                     f"| {mean_sd([r['events'] for r in rs])[0]:.0f} | {mean_sd([r['seconds'] for r in rs])[0]:.0f} |")
    lines.append("")
    lines.append(f"Bažant's law fitted: B f_t = {fit[0] / 1e6:.3f} MPa ({fit[0] / F_T:.3f} f_t), W0 = {fit[1] * 1e3:.0f} mm; "
                 f"l_ch = E G_F / f_t² = {E * G_F / F_T ** 2 * 1e3:.0f} mm.")
    write_report(out, "size-effect", "\n".join(lines) + "\n", results)
    if a.figure:
        figure(results, fit, a.figure)


if __name__ == "__main__":
    main(sys.argv[1:])
