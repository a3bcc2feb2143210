"""Shared by the Python module's tests: the repository's cases, the command
line, and reduced versions of the paper's runs that take a second or less."""
import csv
import json
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PLATE = str(ROOT / "cases/plate-elastic.toml")
FRACTURE = str(ROOT / "cases/plate-fracture-homogeneous.toml")
# The fracture plate on 1126 particles with a larger hole, which breaks in 1 s.
FRACTURE_REDUCED = ["lattice.subdivisions=60", "lattice.rows=19", "defects[0].radius=0.0167",
                    "defects[0].centre=[0.2, 0.05196152422706632]", "fracture.strength=40e6",
                    "time.end_time=2.5e-3", "time.safety=0.1"]


def run_cli(case, overrides, out):
    """latdem run CASE --set ... --out OUT on one thread; returns the run folder."""
    subprocess.run([os.environ["LATDEM_BINARY"], "run", str(case), "-q", "--threads", "1", "--out", str(out),
                    *[a for o in overrides for a in ("--set", o)]], check=True)
    return Path(out)


def read_history(folder):
    """history.csv as {column: [float]} (17 significant digits: equal floats are equal bits)."""
    with open(Path(folder) / "history.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def read_summary(folder):
    return json.loads((Path(folder) / "summary.json").read_text())


# What differs between two runs of the same case: how long they took and where from.
RUN_SPECIFIC = ("wall_time_s", "particle_steps_per_second", "case", "threads", "threads_available", "memory")


def comparable(summary):
    return {k: v for k, v in summary.items() if k not in RUN_SPECIFIC}


@pytest.fixture
def plate():
    return PLATE
