#!/usr/bin/python3
"""A table of latdem runs, one row per result folder, from the files the runs
wrote (summary.json and resolved-case.toml; never from latdem's terminal
output). Python 3.11 standard library only.

  fracture table (runs with [fracture]): strengths (what the capacities come
    from: sigma_0, f_t or G_F, and the softening), broken springs when the
    loading wall stops and at the end, the first break (time, where), the
    peak tension, per wall the peak reaction and the fracture duration, the
    energy balance, the run time;
  elastic table (otherwise): spring model, kinematics, Poisson's ratio, and
    per probe u and q, per wall R_x, at the end and averaged over the run.

Usage: tools/summarize_runs.py [--fracture | --elastic] [--walls AB,CD] RUN_DIR ...
(default: the fracture table if any run has [fracture], else the elastic one;
the first wall of the case, AB in the paper's cases)
"""
import csv
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import run_info  # noqa: E402


def num(value, scale=1.0, digits=3, fmt="f"):
    """A number scaled and formatted, or '-' for a missing one."""
    if value is None:
        return "-"
    return f"{value * scale:.{digits}{fmt}}"


def print_table(header, rows, notes=(), left=(0,)):
    """An aligned plain-text table: the columns in `left` left-aligned, the others right-aligned."""
    header = [h if isinstance(h, tuple) else (h, "") for h in header]
    widths = [max(len(h[0]), len(h[1]), *(len(r[k]) for r in rows)) for k, h in enumerate(header)]

    def line(cells):
        cells = [c.ljust(w) if k in left else c.rjust(w) for k, (c, w) in enumerate(zip(cells, widths))]
        return "  ".join(cells).rstrip()

    print(line([h[0] for h in header]))
    if any(h[1] for h in header):
        print(line([h[1] for h in header]))
    print("  ".join("-" * w for w in widths))
    for r in rows:
        print(line(r))
    for n in notes:
        print(n)


def energy_error(summary):
    """(external work - kinetic - elastic - damping - fracture energy) / external work, or None."""
    e = summary.get("energy") or {}
    work = e.get("external_work")
    if not work:
        return None
    fracture = e.get("fracture", (summary.get("fracture") or {}).get("fracture_energy", 0.0)) or 0.0
    return (work - e.get("kinetic", 0.0) - e.get("elastic", 0.0) - e.get("damping_work", 0.0) - fracture) / work


def broken_until(run_dir, fracture, t):
    """Broken springs at time t: those broken from the start (a slit's; broken_springs
    less breaks in summary.json) and the breaks breaks.csv lists until t; '-' without it."""
    path = Path(run_dir) / "breaks.csv"
    if not path.exists():
        return "-"
    initially = (fracture.get("broken_springs") or 0) - (fracture.get("breaks") or 0)
    with open(path, newline="") as f:
        return max(initially, 0) + sum(1 for r in csv.DictReader(f) if float(r["time"]) <= t)


def distribution(case):
    """'homogeneous', 'Gaussian', 'Weibull m = 10' and the standard deviation (Pa, or None)."""
    fr = case.get("fracture") or {}
    dist = fr.get("distribution", "homogeneous")
    if dist == "gaussian":
        return "Gaussian", fr.get("standard_deviation")
    if dist == "weibull":
        return f"Weibull m = {fr.get('weibull_modulus', '?'):g}", None
    return dist, None


def capacity(case):
    """What the springs' capacities come from, in ASCII: 'sigma_0 62.5 MPa',
    'f_t 3 MPa' or 'G_F 100 J/m^2'; '-' without [fracture]."""
    fr = case.get("fracture") or {}
    if "strength" in fr:
        return f"sigma_0 {fr['strength'] * 1e-6:.4g} MPa"
    if "tensile_strength" in fr:
        return f"f_t {fr['tensile_strength'] * 1e-6:.4g} MPa"
    if "fracture_energy" in fr:
        return f"G_F {fr['fracture_energy']:.4g} J/m^2"
    return "-"


def softening(case):
    """'-' for brittle springs; 'linear, G_F 100 J/m^2' or 'linear, 0.01 mm' (the softening length)."""
    fr = case.get("fracture") or {}
    if fr.get("softening", "none") != "linear":
        return "-"
    # With a strength, the fracture energy sets how far the force falls, not the capacity.
    if "fracture_energy" in fr and ("strength" in fr or "tensile_strength" in fr):
        return f"linear, G_F {fr['fracture_energy']:.4g} J/m^2"
    if "softening_length" in fr:
        return f"linear, {fr['softening_length'] * 1e3:.4g} mm"
    return "linear"


def fracture_table(runs, walls):
    """Two tables, one row per run in each: the strengths and the breaks; the
    wall reactions, the energy balance and the run time."""
    stops = {run_info.wall_stop(c) for _, c, _ in runs}
    stop = stops.pop() if len(stops) == 1 else None
    head1 = ["run", ("strengths", ""), ("capacity", "from"), ("softening", ""), ("sd", "MPa")]
    head1 += [("broken at", f"{stop[1]} stop")] if stop else []
    head1 += [("broken", "at end"), ("first break", "ms"), ("first break at", "(x, y) mm"),
              ("peak tension", "MPa"), ("", "/capacity")]
    head2 = ["run"]
    for w in walls:
        head2 += [(f"{w} peak", "kN"), ("at", "ms"), (f"{w} fracture", "duration ms")]
    head2 += [("energy", "balance"), ("run time", "s")]
    rows1, rows2, notes, ends = [], [], [], set()
    for d, case, s in runs:
        fr = case.get("fracture")
        dist, sd = distribution(case)
        row1 = [d.name, dist if fr else "no [fracture]", capacity(case), softening(case), num(sd, 1e-6, 4, "g")]
        row2 = [d.name]
        f = (s or {}).get("fracture")
        if s is None or f is None:
            rows1.append(row1 + ["-"] * (len(head1) - len(row1)))
            rows2.append(row2 + ["-"] * (len(head2) - len(row2)))
            if s is None:
                notes.append(f"{d.name}: no summary.json (the run has not ended)")
            continue
        ends.add(num(s.get("end_time"), 1e3, 2))
        fb = f.get("first_break")
        pt = f.get("peak_tension") or {}
        row1 += [str(broken_until(d, f, stop[0]))] if stop else []
        row1 += [str(f.get("broken_springs", "-")), num(fb["time"] if fb else None, 1e3, 3),
                 f"({fb['x'] * 1e3:.1f}, {fb['y'] * 1e3:.1f})" if fb else "none",
                 num(pt.get("stress"), 1e-6, 1), num(pt.get("ratio_to_capacity"), 1.0, 2)]
        for w in walls:
            fw = (f.get("walls") or {}).get(w) or {}
            row2 += [num(fw.get("peak_reaction"), 1e-3, 1), num(fw.get("peak_time"), 1e3, 3),
                     num(fw.get("fracture_duration"), 1e3, 3)]
        row2 += [num(energy_error(s), 1.0, 1, "e"), num(s.get("wall_time_s"), 1.0, 3, "g")]
        rows1.append(row1)
        rows2.append(row2)
    if stop:
        notes.append(f"broken at {stop[1]} stop: when {stop[1]} reached {abs(stop[2]) * 1e3:.3g} mm and stopped "
                     f"(t = {stop[0] * 1e3:.3g} ms; from breaks.csv).")
    notes += [
        f"broken at end: at the end of the run ({', '.join(sorted(ends)) or '-'} ms). First break at: the spring's "
        "midpoint, reference positions.",
        "peak tension: the highest F/A_eff an intact spring reached, and F over its own capacity (1: it broke).",
    ]
    print_table(head1, rows1, notes, left=(0, 1, 2, 3))
    print()
    print_table(head2, rows2, [
        "peak: the largest |R| of the wall's reaction (pushed or pulled); fracture duration: from the first break until the "
        "reaction fell below 5 % of its peak.",
        "energy balance: (external work - kinetic - elastic - fracture - damping energy) / external work, at the end.",
        "run time: wall-clock seconds of the step loop (summary.json's wall_time_s)."])


def loading_axis(runs, wall):
    """'x' or 'y': the component along which the first run that has the wall loads
    through it (run_info.reaction_components: the plate's AB and CD x, a bar
    pulled at its top y); x where no run says."""
    for _, case, _ in runs:
        for name, axis in run_info.reaction_components(case):
            if name == wall:
                return axis
    return "x"


def elastic_table(runs, walls):
    axes = {w: loading_axis(runs, w) for w in walls}
    probes = []
    for _, _, s in runs:
        for p in (s or {}).get("probes", {}):
            if p not in probes:
                probes.append(p)
    header = ["run", "model", ("kinematics", ""), ("nu", "")]
    for p in probes:
        header += [(f"u_{p} end", "mm"), (f"q_{p} end", "mm")]
    for w in walls:
        header += [(f"R_{w},{axes[w]} end", "kN")]
    for p in probes:
        header += [(f"u_{p} avg", "mm"), (f"q_{p} avg", "mm")]
    for w in walls:
        header += [(f"R_{w},{axes[w]} avg", "kN")]
    header += [("end", "ms"), ("run time", "s")]
    rows, notes = [], []
    for d, case, s in runs:
        model = run_info.run_model(case)
        row = [d.name, run_info.model_name(model), "-" if model == "fem" else run_info.kinematics(case),
               num(run_info.poisson_ratio(case), 1.0, 2)]
        if s is None:
            rows.append(row + ["-"] * (len(header) - len(row)))
            notes.append(f"{d.name}: no summary.json (the run has not ended)")
            continue
        ps, ws = s.get("probes", {}), s.get("walls", {})
        for p in probes:
            fin = (ps.get(p) or {}).get("final") or {}
            row += [num(fin.get("ux"), 1e3, 6), num(fin.get("uy"), 1e3, 6)]
        for w in walls:
            row += [num(((ws.get(w) or {}).get("final_reaction") or {}).get(f"R{axes[w]}"), 1e-3, 3)]
        for p in probes:
            avg = (ps.get(p) or {}).get("time_average") or {}
            row += [num(avg.get("ux"), 1e3, 6), num(avg.get("uy"), 1e3, 6)]
        for w in walls:
            row += [num(((ws.get(w) or {}).get("time_average_reaction") or {}).get(f"R{axes[w]}"), 1e-3, 3)]
        row += [num(s.get("end_time"), 1e3, 3), num(s.get("wall_time_s"), 1.0, 3, "g")]
        rows.append(row)
    notes.append("u, q: the probe's displacement along x and y; R: the force the plate exerts on the wall "
                 "(sum of the spring forces on its particles); avg: time average over the whole run.")
    print_table(header, rows, notes, left=(0, 1, 2))


def main():
    args = sys.argv[1:]
    mode, walls, dirs = None, None, []
    while args:
        a = args.pop(0)
        if a in ("--fracture", "--elastic"):
            mode = a[2:]
        elif a == "--walls":
            walls = [w for w in args.pop(0).split(",") if w]
        elif a in ("-h", "--help"):
            sys.exit(__doc__)
        else:
            dirs.append(Path(a))
    if not dirs:
        sys.exit(__doc__)
    runs = [(d, run_info.read_case(d), run_info.read_summary(d)) for d in dirs]
    if mode is None:
        mode = "fracture" if any(c.get("fracture") is not None for _, c, _ in runs) else "elastic"
    if walls is None:
        walls = []
        for _, _, s in runs:
            names = (s or {}).get("walls", {})
            walls += [w for w in names if w not in walls]
        walls = walls[:1]
    (fracture_table if mode == "fracture" else elastic_table)(runs, walls)


if __name__ == "__main__":
    main()
