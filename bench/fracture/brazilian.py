#!/usr/bin/python3
"""The Brazilian test (docs/benchmarks.md): cases/brazilian-disc.toml pressed
between its platens until it splits, against its calibrated tensile strength
f_t (fracture.tensile_strength) and the f_t the same lattice material has in
direct tension between rollers (cases/direct-tension.toml), for several
random-lattice seeds. The splitting stress is 2P/(pi D t), P the top platen's
peak push; the direct tensile strength the bar's peak pull over its
cross-section.

Usage: bench/fracture/brazilian.py [--latdem build/bin/latdem] [--out results/brazilian]
                                   [--seeds 1,2,3,4,5] [--tensile-strength 3e6] [--arcs 2.5,5,10] [--jobs 2]
                                   [--softening linear|bilinear|exponential --fracture-energy 100]
About 10 s a run on one core of the 2-core VM of docs/performance.md (brittle
springs); with --softening every run's springs soften to G_F
(fracture.softening, docs/fracture.md "Softening triangle springs", their
default criterion rankine), about 2-3 times that.
"""
import argparse
import concurrent.futures
import csv
import json
import math
import subprocess
import sys
from pathlib import Path

from fracture_bench import mean_sd, read_csv, write_report

ROOT = Path(__file__).resolve().parents[2]
DISC, BAR = ROOT / "cases/brazilian-disc.toml", ROOT / "cases/direct-tension.toml"
TRACTION_DISC = ROOT / "cases/brazilian-disc-traction.toml"
PRESSURE, RAMP = 40e6, 5e-3  # the traction case's peak pressure on its arcs (Pa) and its ramp time (s)
D, T = 0.1, 0.01  # the disc's diameter and thickness, m
BAR_WIDTH = 0.05  # m


def peak(folder, column):
    rows = read_csv(folder / "history.csv")
    best = max(rows, key=lambda r: abs(float(r[column])))
    b0 = float(rows[0]["broken_springs"])
    first = next((r for r in rows if float(r["broken_springs"]) > b0), None)
    return abs(float(best[column])), float(best["time"]), (abs(float(first[column])) if first else float("nan"))


def loaded_length(folder, from_deg=80.0, to_deg=100.0, radius=D / 2, spacing=0.002):
    """The boundary length the top arc's traction acts on, m: the polygon
    through the arc's particles (those within half a spacing of the circle),
    which are joined by the boundary edges latdem loads."""
    with open(folder / "particles.csv", newline="") as f:
        pts = [(float(r["x"]), float(r["y"])) for r in csv.DictReader(f)]
    arc = sorted((math.degrees(math.atan2(y, x)), x, y) for x, y in pts
                 if abs(math.hypot(x, y) - radius) <= 0.5 * spacing
                 and from_deg <= math.degrees(math.atan2(y, x)) <= to_deg)
    return sum(math.hypot(b[1] - a[1], b[2] - a[2]) for a, b in zip(arc, arc[1:]))


LAW = []  # --set options of the springs' law, for every run (main sets them)


def run_traction(latdem, out, seed, strength):
    """The disc under rising tractions on its arcs (±10°): the splitting
    stress when the crack runs (a hundred springs broken) and at the first break."""
    folder = out / f"disc-traction-seed{seed}"
    subprocess.run([latdem, "run", str(TRACTION_DISC), "-q", "--threads", "1", "--out", str(folder),
                    "--set", f"lattice.seed={seed}", "--set", f"fracture.tensile_strength={strength!r}", *LAW],
                   check=True, stdout=subprocess.DEVNULL)
    rows = read_csv(folder / "history.csv")
    length = loaded_length(folder)
    def stress(t):
        return 2 * PRESSURE * min(t / RAMP, 1.0) * T * length / (math.pi * D * T)
    run_row = next(r for r in rows if float(r["broken_springs"]) >= 100)
    summary = json.loads((folder / "summary.json").read_text())
    first_xy = summary["fracture"]["first_break"]
    return {"kind": "disc-traction", "seed": seed, "arc": 10.0, "stress": stress(float(run_row["time"])),
            "at_first_break": stress(first_xy["time"]), "time": float(run_row["time"]),
            "first_break_at": (first_xy["x"], first_xy["y"]), "loaded_length": length}


def run(latdem, out, kind, seed, strength, arc=None):
    if kind == "disc-traction":
        return run_traction(latdem, out, seed, strength)
    folder = out / (f"{kind}-seed{seed}" if arc is None else f"{kind}-arc{arc:g}-seed{seed}")
    common = ["-q", "--threads", "1", "--out", str(folder), "--set", f"lattice.seed={seed}",
              "--set", f"fracture.tensile_strength={strength!r}", "--set", "output.snapshot_interval=0.0", *LAW]
    if kind == "disc":
        # The platens hold the arcs within `arc` degrees of the poles.
        cmd = [latdem, "run", str(DISC), *common, "--set", "walls[0].uy={velocity=-0.01, end_displacement=-1e-3}",
               # Softening discs on narrow platens split later (±5°: past 5 ms).
               "--set", f"time.end_time={8e-3 if LAW else 5e-3!r}",
               "--set", f"node_sets.top_arc.arc.from_degrees={90 - arc!r}",
               "--set", f"node_sets.top_arc.arc.to_degrees={90 + arc!r}",
               "--set", f"node_sets.bottom_arc.arc.from_degrees={270 - arc!r}",
               "--set", f"node_sets.bottom_arc.arc.to_degrees={270 + arc!r}"]
    else:
        cmd = [latdem, "run", str(BAR), *common]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    if kind == "disc":
        p, t, first = peak(folder, "platen_top_Ry")
        stress, at_first = 2 * p / (math.pi * D * T), 2 * first / (math.pi * D * T)
    else:
        p, t, first = peak(folder, "top_Ry")
        stress, at_first = p / (BAR_WIDTH * T), first / (BAR_WIDTH * T)
    summary = json.loads((folder / "summary.json").read_text())
    first_xy = summary["fracture"]["first_break"]
    where = (first_xy["x"], first_xy["y"]) if first_xy else (float("nan"), float("nan"))
    return {"kind": kind, "seed": seed, "arc": arc, "stress": stress, "at_first_break": at_first, "time": t,
            "first_break_at": where}


def main(argv):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--latdem", default=str(ROOT / "build/bin/latdem"))
    p.add_argument("--out", default=str(ROOT / "results/brazilian"))
    p.add_argument("--seeds", default="1,2,3,4,5")
    p.add_argument("--tensile-strength", type=float, default=3e6, help="f_t, Pa")
    p.add_argument("--arcs", default="2.5,5,10", help="half-widths of the platens' arcs, degrees")
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--softening", choices=["linear", "bilinear", "exponential"],
                   help="softening springs along this curve (default: brittle springs)")
    p.add_argument("--fracture-energy", type=float, default=100.0, help="G_F with --softening, J/m^2")
    args = p.parse_args(argv[1:])
    if args.softening:
        LAW.extend(["--set", f"fracture.softening=\"{args.softening}\"",
                    "--set", f"fracture.fracture_energy={args.fracture_energy!r}"])
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    seeds = [int(s) for s in args.seeds.split(",")]
    arcs = [float(a) for a in args.arcs.split(",")]
    jobs = [("disc", s, a) for a in arcs for s in seeds] + [("bar", s, None) for s in seeds]
    jobs += [("disc-traction", s, None) for s in seeds]
    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        results = list(pool.map(lambda j: run(args.latdem, out, j[0], j[1], args.tensile_strength, j[2]), jobs))
    bar = [r for r in results if r["kind"] == "bar"]
    mt, st, _ = mean_sd([b["stress"] for b in bar])
    lines = ["| specimen | seed | strength (MPa) | at the first break (MPa) | first break at (x, y) mm |",
             "|---|---:|---:|---:|---|"]
    for r in results:
        if r["kind"] == "bar":
            name = "bar, direct tension f_t"
        elif r["kind"] == "disc-traction":
            name = "disc, tractions on ±10°, 2P/(πDt) as the crack runs"
        else:
            name = f"disc, platens ±{r['arc']:g}°, 2P/(πDt)"
        x, y = r["first_break_at"]
        lines.append(f"| {name} | {r['seed']} | {r['stress'] / 1e6:.3f} | {r['at_first_break'] / 1e6:.3f} | "
                     f"({x * 1e3:.1f}, {y * 1e3:.1f}) |")
    lines.append("")
    ft = args.tensile_strength
    lines.append(f"calibrated f_t = {ft / 1e6:g} MPa; direct tension between rollers: peak {mt / 1e6:.3f} ± {st / 1e6:.3f} MPa "
                 f"({mt / ft:.3f} of f_t)")
    for a in arcs:
        ms, ss, _ = mean_sd([r["stress"] for r in results if r["kind"] == "disc" and r["arc"] == a])
        lines.append(f"platens ±{a:g}°: 2P/(πDt) = {ms / 1e6:.3f} ± {ss / 1e6:.3f} MPa, {ms / ft:.3f} of the calibrated "
                     f"f_t, {ms / mt:.3f} of direct tension's")
    trac = [r for r in results if r["kind"] == "disc-traction"]
    ms, ss, _ = mean_sd([r["stress"] for r in trac])
    mf, sf, _ = mean_sd([r["at_first_break"] for r in trac])
    lines.append(f"tractions on ±10°: 2P/(πDt) = {ms / 1e6:.3f} ± {ss / 1e6:.3f} MPa as the crack runs ({ms / ft:.3f} of f_t), "
                 f"{mf / 1e6:.3f} ± {sf / 1e6:.3f} MPa at the first break ({mf / ft:.3f}); "
                 f"a strain criterion at the centre (σ_y = −3σ_x) predicts 1/(1 + 3ν) = {1 / (1 + 3 * 0.2):.3f}")
    text = "\n".join(lines) + "\n"
    write_report(out, "brazilian", text, results)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
