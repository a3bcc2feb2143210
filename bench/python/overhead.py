#!/usr/bin/python3
"""What driving latdem from Python costs (issue 14: < 3 % over the CLI's run
of the plate, callbacks excluded). Runs cases/plate-elastic.toml with the
command line (its summary.json wall_time_s: the step loop with its history
rows and snapshots), with the module's Simulation.run() keeping the rows in
memory, and with run() writing the command line's files (build(out=...)),
in turn, --repeat times each, one thread, and prints the medians and their
ratios. All three step the same driver (io::CaseRun); Python steps it in
chunks of 64 with the GIL released.

Usage: PYTHONPATH=build/python bench/python/overhead.py [--latdem build/bin/latdem] [--repeat 5] [--set key=value ...]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PLATE = str(ROOT / "cases/plate-elastic.toml")


def main(argv):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--latdem", default=str(ROOT / "build/bin/latdem"))
    p.add_argument("--repeat", type=int, default=5)
    p.add_argument("--set", action="append", default=[], dest="overrides")
    args = p.parse_args(argv[1:])
    os.environ["OMP_NUM_THREADS"] = "1"
    import latdem
    cli, py, py_files = [], [], []
    for _ in range(args.repeat):
        with tempfile.TemporaryDirectory() as tmp:
            out = Path(tmp) / "run"
            subprocess.run([args.latdem, "run", PLATE, "-q", "--threads", "1", "--out", str(out),
                            "--set", "output.snapshot_interval=0.0",
                            *[a for o in args.overrides for a in ("--set", o)]], check=True, stdout=subprocess.DEVNULL)
            cli.append(json.loads((out / "summary.json").read_text())["wall_time_s"])
        sim = latdem.load_case(PLATE, args.overrides).build()
        start = time.perf_counter()
        sim.run()
        py.append(time.perf_counter() - start)
        with tempfile.TemporaryDirectory() as tmp:
            files = latdem.load_case(PLATE, args.overrides + ["output.snapshot_interval=0.0"]).build(out=tmp + "/run")
            start = time.perf_counter()
            files.run()
            py_files.append(time.perf_counter() - start)
    c, q, f = statistics.median(cli), statistics.median(py), statistics.median(py_files)
    print(f"plate, {sim.particle_count} particles, {sim.steps_done} steps, one thread, {args.repeat} runs each")
    print(f"CLI run loop (wall_time_s): median {c:.3f} s, all {', '.join(f'{x:.3f}' for x in cli)}")
    print(f"Python Simulation.run():    median {q:.3f} s, all {', '.join(f'{x:.3f}' for x in py)}")
    print(f"Python run(), with files:   median {f:.3f} s, all {', '.join(f'{x:.3f}' for x in py_files)}")
    print(f"Python / CLI = {q / c:.4f} (rows in memory), {f / c:.4f} (the same files)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
