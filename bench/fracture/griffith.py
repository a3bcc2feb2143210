#!/usr/bin/python3
"""Griffith's benchmark (docs/benchmarks.md): cases/griffith-centre-crack.toml
for several half crack lengths a and lattice spacings L, each pulled until it
fails; the failure stress (the top wall's peak pull over W s) against LEFM's
sigma_c = sqrt(E' G_F / (pi a)) / sqrt(sec(pi a / W)) (Feddersen's
finite-width correction), the log-log slope of sigma_c sqrt(sec) against a
(LEFM: -1/2), and a figure.

Usage: bench/fracture/griffith.py [--latdem build/bin/latdem] [--out results/griffith]
                                  [--spacings 0.002,0.001] [--a 0.01,0.015,0.02,0.03,0.04,0.05]
                                  [--seeds 1,2,3,4,5 --random-a 0.02,0.04 --random-spacing 0.002
                                   --random-tensile-strength 10e6]
                                  [--softening 5e6,10e6,15e6,20e6 --softening-a ... --softening-spacing 0.002]
                                  [--guess 2.6] [--jobs 2]
(--spacings "" skips the brittle hex runs.) Softening runs are linear
softening springs (fracture.softening = "linear") of peak strength sigma_0 with
the same G_F; their step costs several times the brittle one. With
--random-tensile-strength f_t the random lattices' triangle springs soften
(linear, to the same G_F, from f_t: docs/fracture.md "Softening triangle
springs") instead of breaking at once.
Each run takes 5-10 s at L = 2 mm and 30-60 s at L = 1 mm on one core of the
2-core VM of docs/performance.md; runs go --jobs at a time, one thread each.
"""
import argparse
import concurrent.futures
import json
import math
import subprocess
import sys
from pathlib import Path

from fracture_bench import crack_row_y, read_csv, write_report

ROOT = Path(__file__).resolve().parents[2]
CASE = ROOT / "cases/griffith-centre-crack.toml"
W, H, S = 0.2, 0.2, 0.01  # the case's plate, m
E, G_F, VELOCITY = 17.1e9, 40.0, 0.01  # Pa (plane stress: E' = E), J/m^2, m/s


def griffith(a):
    return math.sqrt(E * G_F / (math.pi * a)) / math.sqrt(1.0 / math.cos(math.pi * a / W))


RANDOM_TENSILE = [None]  # --random-tensile-strength (main sets it)


def run(latdem, out, spacing, a, guess_factor, seed=None, softening=None):
    """One run (seed: on a random lattice of that seed; softening: linear
    softening springs of that peak strength, Pa); returns its failure stresses, Pa."""
    lattice = "hex" if seed is None else f"random{seed}"
    tensile = RANDOM_TENSILE[0] if seed is not None else None
    tag = "" if softening is None else f"-soft{softening / 1e6:g}MPa"
    tag += "" if tensile is None else f"-soft-ft{tensile / 1e6:g}MPa"
    folder = out / f"{lattice}-L{spacing * 1e3:g}mm-a{a * 1e3:g}mm{tag}"
    # On the hex lattice the crack lies between two rows; a random lattice has none.
    y = crack_row_y(spacing, H) if seed is None else 0.5 * H
    # Long enough to reach guess_factor times LEFM's failure stress, plus a margin.
    strain = guess_factor * griffith(a) / E
    end_time = 1.3 * strain * H / VELOCITY
    cmd = [
        latdem, "run", str(CASE), "-q", "--threads", "1", "--out", str(folder),
        "--set", f"lattice.spacing={spacing!r}",
        "--set", f"defects[0].from=[{0.1 - a!r}, {y!r}]",
        "--set", f"defects[0].to=[{0.1 + a!r}, {y!r}]",
        "--set", f"time.end_time={end_time!r}",
    ]
    if softening is not None:
        cmd += ["--set", "fracture.softening=linear", "--set", f"fracture.strength={softening!r}"]
    if seed is not None:
        cmd += ["--set", "lattice.kind=random", "--set", f"lattice.seed={seed}", "--set", "springs.model=triangle_springs"]
    if tensile is not None:
        cmd += ["--set", "fracture.softening=linear", "--set", f"fracture.tensile_strength={tensile!r}"]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    rows = read_csv(folder / "history.csv")
    b0 = float(rows[0]["broken_springs"])
    peak = max(-float(r["top_Ry"]) for r in rows) / (W * S)
    first = next((r for r in rows if float(r["broken_springs"]) > b0), None)
    at_first = -float(first["top_Ry"]) / (W * S) if first else float("nan")
    summary = json.loads((folder / "summary.json").read_text())
    law = "" if softening is None else f", softening σ0 = {softening / 1e6:g} MPa"
    law += "" if tensile is None else f", softening f_t = {tensile / 1e6:g} MPa"
    return {"lattice": lattice + law,
            "softening": softening, "seed": seed, "spacing": spacing, "a": a, "peak": peak, "first_break": at_first, "broke": first is not None,
            "lefm": griffith(a), "seconds": summary["wall_time_s"]}


def slope(points):
    """Least-squares slope of log(sigma sqrt(sec)) against log(a)."""
    xs = [math.log(p["a"]) for p in points]
    ys = [math.log(p["peak"] * math.sqrt(1.0 / math.cos(math.pi * p["a"] / W))) for p in points]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)


def main(argv):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--latdem", default=str(ROOT / "build/bin/latdem"))
    p.add_argument("--out", default=str(ROOT / "results/griffith"))
    p.add_argument("--spacings", default="0.002,0.001")
    p.add_argument("--a", default="0.01,0.015,0.02,0.03,0.04,0.05")
    p.add_argument("--seeds", default="", help="also random lattices of these seeds (e.g. 1,2,3,4,5), at --random-a")
    p.add_argument("--random-a", default="0.02,0.04")
    p.add_argument("--random-spacing", type=float, default=0.002)
    p.add_argument("--random-tensile-strength", type=float, default=None,
                   help="the random lattices' triangle springs soften from this f_t (Pa) instead of breaking at once")
    p.add_argument("--softening", default="",
                   help="also hex lattices of linear softening springs of these peak strengths σ0 (Pa), at --softening-a")
    p.add_argument("--softening-a", default="0.01,0.02,0.03,0.04,0.05")
    p.add_argument("--softening-spacing", type=float, default=0.002)
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--replot", nargs="+", metavar="GRIFFITH_JSON",
                   help="run nothing: the table and figure of earlier runs' griffith.json files, together")
    p.add_argument("--guess", type=float, default=2.6, help="end each run past this multiple of LEFM's stress")
    args = p.parse_args(argv[1:])
    RANDOM_TENSILE[0] = args.random_tensile_strength
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    spacings = [float(s) for s in args.spacings.split(",") if s]
    lengths = [float(s) for s in args.a.split(",")]
    jobs = [(L, a, None) for L in spacings for a in lengths]
    seeds = [int(s) for s in args.seeds.split(",") if s]
    jobs += [(args.random_spacing, float(a), seed) for a in args.random_a.split(",") for seed in seeds]
    jobs = [j + (None,) for j in jobs]
    jobs += [(args.softening_spacing, float(a), None, float(s)) for s in args.softening.split(",") if s
             for a in args.softening_a.split(",")]
    if args.replot:
        results = [r for f in args.replot for r in json.loads(Path(f).read_text())]
        spacings = sorted({r["spacing"] for r in results if r["seed"] is None and r.get("softening") is None}, reverse=True)
        lengths = sorted({r["a"] for r in results})
        seeds = sorted({r["seed"] for r in results if r["seed"] is not None})
        for r in results:
            r.setdefault("softening", None)
    else:
        with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
            results = list(pool.map(lambda j: run(args.latdem, out, j[0], j[1], args.guess, j[2], j[3]), jobs))

    lines = ["| lattice | L (mm) | a (mm) | a / L | LEFM σ_c (MPa) | latdem peak (MPa) | at first break (MPa) | peak / LEFM | run (s) |",
             "|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in results:
        lines.append(f"| {r['lattice']} | {r['spacing'] * 1e3:g} | {r['a'] * 1e3:g} | {r['a'] / r['spacing']:.0f} | {r['lefm'] / 1e6:.3f} | "
                     f"{r['peak'] / 1e6:.3f} | {r['first_break'] / 1e6:.3f} | {r['peak'] / r['lefm']:.3f} | "
                     f"{r['seconds']:.1f} |" + ("" if r["broke"] else " (no break)"))
    lines.append("")
    for L in spacings:
        pts = [r for r in results if r["spacing"] == L and r["broke"] and r["seed"] is None and r["softening"] is None]
        if len(pts) >= 2:
            ratios = [r["peak"] / r["lefm"] for r in pts]
            lines.append(f"L = {L * 1e3:g} mm: log-log slope of σ_c·√sec(πa/W) against a = {slope(pts):.3f} (LEFM −0.5); "
                         f"peak / LEFM {min(ratios):.3f} … {max(ratios):.3f}, mean {sum(ratios) / len(ratios):.3f}")
    for sigma0, L in sorted({(r["softening"], r["spacing"]) for r in results if r["softening"] is not None}):
        pts = [r for r in results if r["softening"] == sigma0 and r["spacing"] == L and r["broke"]]
        if len(pts) >= 2:
            ratios = [r["peak"] / r["lefm"] for r in pts]
            lines.append(f"softening σ0 = {sigma0 / 1e6:g} MPa, L = {L * 1e3:g} mm: log-log slope {slope(pts):.3f} (LEFM −0.5); "
                         f"peak / LEFM {min(ratios):.3f} … {max(ratios):.3f}, mean {sum(ratios) / len(ratios):.3f}")
    for a in sorted({r["a"] for r in results if r["seed"] is not None}):
        ratios = [r["peak"] / r["lefm"] for r in results if r["seed"] is not None and r["a"] == a and r["broke"]]
        if ratios:
            mean = sum(ratios) / len(ratios)
            sd = math.sqrt(sum((x - mean) ** 2 for x in ratios) / max(1, len(ratios) - 1))
            lines.append(f"random lattices, L = {args.random_spacing * 1e3:g} mm, a = {a * 1e3:g} mm, {len(ratios)} seeds: "
                         f"peak / LEFM mean {mean:.3f}, standard deviation {sd:.3f}")
    text = "\n".join(lines) + "\n"
    write_report(out, "griffith", text, results)

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    a_line = [min(lengths) * (max(lengths) / min(lengths)) ** (k / 50) for k in range(51)]
    ax.loglog([x * 1e3 for x in a_line], [griffith(x) / 1e6 for x in a_line], "k-", lw=1,
              label="LEFM: √(E G_F / πa) / √sec(πa/W)")
    for L, marker in zip(spacings, "os^v"):
        pts = [r for r in results if r["spacing"] == L and r["broke"] and r["seed"] is None and r["softening"] is None]
        ax.loglog([r["a"] * 1e3 for r in pts], [r["peak"] / 1e6 for r in pts], marker, ms=6,
                  label=f"latdem, hex L = {L * 1e3:g} mm (peak pull)")
    rnd = [r for r in results if r["seed"] is not None and r["broke"]]
    if rnd:
        ax.loglog([r["a"] * 1e3 for r in rnd], [r["peak"] / 1e6 for r in rnd], "x", ms=6, color="tab:red",
                  label=f"latdem, random L = {args.random_spacing * 1e3:g} mm, {len(seeds)} seeds")
    soft = sorted({(r["softening"], r["spacing"]) for r in results if r["softening"] is not None})
    for (sigma0, L), marker in zip(soft, "DPX*hd<>"):
        pts = sorted((r for r in results if r["softening"] == sigma0 and r["spacing"] == L), key=lambda r: r["a"])
        ax.loglog([r["a"] * 1e3 for r in pts], [r["peak"] / 1e6 for r in pts], marker + "--", ms=5, lw=0.8,
                  label=f"latdem, hex L = {L * 1e3:g} mm, softening σ0 = {sigma0 / 1e6:g} MPa")
    ax.set_xlabel("half crack length a (mm)")
    ax.set_ylabel("failure stress (MPa)")
    springs = "brittle and softening springs" if soft and spacings else ("softening springs" if soft else "brittle springs")
    ax.set_title(f"Griffith, centre crack, W = {W * 1e3:g} mm, G_F = {G_F:g} J/m², {springs}", fontsize=9)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "griffith.png", dpi=150)
    print(out / "griffith.png")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
