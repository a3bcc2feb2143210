#!/usr/bin/env python3
"""Compares latdem's history.csv with the lammps-history.txt of its LAMMPS export.

    compare_histories.py HISTORY.csv LAMMPS-HISTORY.txt [--tolerance 1e-6] [COLUMN ...]

Rows are matched by step. For each column (default: every column the two
files share except step and time) it prints the largest absolute difference
over the run and that difference relative to the peak |value| in latdem's
history, and exits 1 if any relative difference exceeds the tolerance (or
the files share no step).
"""
import argparse
import sys


def read_latdem(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
        rows = [[float(v) for v in line.split(",")] for line in f if line.strip()]
    return header, rows


def read_lammps(path):
    header, rows = None, []
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line:
                continue
            if line.startswith("#"):
                if header is None:
                    header = line[1:].split()
                continue
            rows.append([float(v) for v in line.split()])
    return header, rows


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("latdem")
    p.add_argument("lammps")
    p.add_argument("columns", nargs="*")
    p.add_argument("--tolerance", type=float, default=1e-6)
    a = p.parse_args()
    lh, lr = read_latdem(a.latdem)
    mh, mr = read_lammps(a.lammps)
    columns = a.columns or [c for c in lh if c in mh and c not in ("step", "time")]
    by_step = {int(r[mh.index("step")]): r for r in mr}
    common = [r for r in lr if int(r[lh.index("step")]) in by_step]
    if not common:
        print("compare: no step in common", file=sys.stderr)
        return 1
    ok = True
    print(f"{'column':>16} {'peak |latdem|':>14} {'max |diff|':>12} {'relative':>10}   ({len(common)} rows compared)")
    for c in columns:
        if c not in lh or c not in mh:
            print(f"compare: column {c} missing", file=sys.stderr)
            return 1
        i, j = lh.index(c), mh.index(c)
        peak = max(abs(r[i]) for r in lr)
        diff = max(abs(r[i] - by_step[int(r[0])][j]) for r in common)
        rel = diff / peak if peak > 0 else (0.0 if diff == 0 else float("inf"))
        bad = rel > a.tolerance
        ok = ok and not bad
        print(f"{c:>16} {peak:14.6g} {diff:12.3e} {rel:10.3e}{'   FAILS ' + str(a.tolerance) if bad else ''}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
