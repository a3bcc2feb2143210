#!/usr/bin/python3
"""The cost of softening triangle springs (issue 27: a softening run at most
1.5x the brittle run of the same lattice), docs/performance.md.

cases/direct-tension.toml (a 50 x 100 mm bar of a random lattice,
triangle_springs, between rollers) at spacings of about 1e5 and 1e6
particles, pulled at a speed that takes it three times past its peak strain
in a fixed number of steps, so that most of the run is spent damaging it:
- elastic: no [fracture] (the law's pass alone);
- brittle: tensile_strength = 3 MPa, springs breaking at once;
- softening: the same f_t, G_F = 100 J/m^2, linear (docs/fracture.md).
One thread each, one run at a time (their times are compared).

With --specimen notched-beam, the same three laws on a crack that
localises: cases/notched-beam-3pb-fracture.toml on a random lattice
(triangle_springs, nu = 0.2; the notch a slit in all three), loaded to
--end-time (past its peak at about 9.4 ms), so that the damage stays in the
process zone ahead of the notch, as in most fracture tests:
- elastic: no [fracture] (the slit alone);
- brittle: G_F = 100 J/m^2 alone (the case's: strengths from G_F);
- softening: f_t = 3 MPa, G_F = 100 J/m^2, linear.

Usage: bench/fracture/softening_speed.py [--latdem build/bin/latdem] [--out results/softening-speed]
                                         [--spacings 0.00025,0.00008] [--steps 4000] [--history-every 50]
                                         [--specimen bar|notched-beam] [--end-time 0.012]
(the bar: 0.00025 m gives about 1e5 particles, 0.00008 m about 1e6: 1-5 min a run;
the beam: 0.0025 m about 9e3 particles, 0.00125 m about 3.6e4.)
A history row every --history-every steps, as the case's own run has them
(every 49 of its 49 854 steps): the default of 1000 rows a run would put
one every 4 of these steps, and a row costs about a step (its peak tension
and its bound check pass over every spring and particle).
"""
import argparse
import json
import re
import subprocess
import sys
from pathlib import Path

from fracture_bench import write_report

ROOT = Path(__file__).resolve().parents[2]
CASE = ROOT / "cases/direct-tension.toml"
BEAM = ROOT / "cases/notched-beam-3pb-fracture.toml"
BEAM_LATTICE = ["--set", "lattice.kind=random", "--set", "lattice.seed=1", "--set", "springs.model=triangle_springs",
                "--set", "material.poisson_ratio=0.2"]
HEIGHT, F_T, E = 0.1, 3e6, 30e9  # the case's bar (m) and material (Pa)


def time_step(latdem, spacing):
    """The case's dt at this spacing, as `latdem check` states it, s."""
    text = subprocess.run([latdem, "check", str(CASE), "--set", f"lattice.spacing={spacing!r}"], check=True,
                          capture_output=True, text=True).stdout
    return float(re.search(r"dt = ([0-9.e+-]+) s", text).group(1))


def elastic_case(out, case=CASE):
    """The case without its [fracture] table."""
    text = case.read_text()
    start = text.index("[fracture]")
    end = text.index("[[", start)
    path = out / f"{case.stem}-elastic.toml"
    path.write_text(text[:start] + text[end:])
    return path


def notched_beam(args, out):
    """The three laws on the notched beam, per spacing: rows for the report."""
    variants = [
        ("elastic", elastic_case(out, BEAM), []),
        ("brittle", BEAM, []),
        ("softening", BEAM, ["--set", "fracture.softening=linear", "--set", "fracture.tensile_strength=3e6"]),
    ]
    results = []
    for spacing in [float(s) for s in args.spacings.split(",") if s]:
        row = {"spacing": spacing, "end_time": args.end_time}
        for name, case, extra in variants:
            folder = out / f"beam-{name}-L{spacing * 1e3:g}mm"
            cmd = [args.latdem, "run", str(case), "-q", "--threads", "1", "--out", str(folder),
                   "--set", f"lattice.spacing={spacing!r}", "--set", f"time.end_time={args.end_time!r}"]
            subprocess.run(cmd + BEAM_LATTICE + extra, check=True, stdout=subprocess.DEVNULL)
            summary = json.loads((folder / "summary.json").read_text())
            fracture = summary.get("fracture") or {}
            row[name] = {"particles": summary["lattice"]["particles"], "steps": summary["steps"],
                         "seconds": summary["wall_time_s"], "broken": fracture.get("broken_springs", 0)}
        results.append(row)
    return results


def run(latdem, case, folder, spacing, end_time, speed, history_interval, extra):
    cmd = [latdem, "run", str(case), "-q", "--threads", "1", "--out", str(folder),
           "--set", f"lattice.spacing={spacing!r}", "--set", f"time.end_time={end_time!r}",
           "--set", f"walls[1].uy.velocity={speed!r}", "--set", f"output.history_interval={history_interval!r}"] + extra
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    summary = json.loads((folder / "summary.json").read_text())
    fracture = summary.get("fracture") or {}
    return {"particles": summary["lattice"]["particles"], "steps": summary["steps"],
            "seconds": summary["wall_time_s"], "rate": summary["particle_steps_per_second"],
            "broken": fracture.get("broken_springs", 0), "springs": summary["lattice"]["springs"]}


TABLE_HEAD = ("| particles | steps | elastic (s) | brittle (s), broken | softening (s), broken | softening / elastic | "
              "softening / brittle |", "|---:|---:|---:|---:|---:|---:|---:|")


def table_row(row):
    e, b, s = row["elastic"], row["brittle"], row["softening"]
    return (f"| {e['particles']} | {e['steps']} | {e['seconds']:.2f} | {b['seconds']:.2f}, {b['broken']} | "
            f"{s['seconds']:.2f}, {s['broken']} | {s['seconds'] / e['seconds']:.2f} | {s['seconds'] / b['seconds']:.2f} |")


def main(argv):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--latdem", default=str(ROOT / "build/bin/latdem"))
    p.add_argument("--out", default="results/softening-speed")
    p.add_argument("--spacings", default="0.00025,0.00008")
    p.add_argument("--steps", type=int, default=4000)
    p.add_argument("--history-every", type=int, default=50)
    p.add_argument("--specimen", choices=["bar", "notched-beam"], default="bar")
    p.add_argument("--end-time", type=float, default=0.012, help="the notched beam's, s")
    args = p.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    if args.specimen == "notched-beam":
        results = notched_beam(args, out)
        lines = list(TABLE_HEAD)
        for row in results:
            lines.append(table_row(row))
            print(lines[-1], flush=True)
        write_report(out, "softening-speed-notched-beam", "\n".join(lines) + "\n", results)
        return 0
    elastic = elastic_case(out)
    variants = [
        ("elastic", elastic, []),
        ("brittle", CASE, []),
        ("softening", CASE, ["--set", "fracture.softening=linear", "--set", "fracture.fracture_energy=100.0"]),
    ]
    results = []
    lines = list(TABLE_HEAD)
    for spacing in [float(s) for s in args.spacings.split(",") if s]:
        dt = time_step(args.latdem, spacing)
        end_time = args.steps * dt
        # Three times the peak strain (about 1.05 f_t / E) at the end.
        speed = 3.0 * 1.05 * F_T / E * HEIGHT / end_time
        row = {"spacing": spacing, "dt": dt, "speed": speed}
        for name, case, extra in variants:
            row[name] = run(args.latdem, case, out / f"{name}-L{spacing * 1e3:g}mm", spacing, end_time, speed,
                            args.history_every * dt, extra)
        results.append(row)
        lines.append(table_row(row))
        print(lines[-1], flush=True)
    write_report(out, "softening-speed", "\n".join(lines) + "\n", results)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
