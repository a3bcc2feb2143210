"""The Python module (docs/python.md) as a specification: a run from Python
is bitwise the command line's, the state arrays view the engine's memory
without copying and cannot be written, a bad case raises latdem.CaseError
naming its key, file and line, and Ctrl-C stops a long step between steps
with the state intact. Run by ctest (python.pytest) with PYTHONPATH set to
the built module and LATDEM_BINARY to bin/latdem."""
import csv
import math
import os
import signal
import subprocess
import threading
from pathlib import Path

import numpy as np
import pytest

import latdem

ROOT = Path(__file__).resolve().parents[2]
PLATE = str(ROOT / "cases/plate-elastic.toml")


def test_a_python_run_of_the_plate_is_bitwise_the_command_lines(tmp_path):
    overrides = ["time.steps=400"]
    out = tmp_path / "cli"
    subprocess.run([os.environ["LATDEM_BINARY"], "run", PLATE, "-q", "--threads", "1", "--out", str(out),
                    *[a for o in overrides for a in ("--set", o)]], check=True)
    with open(out / "history.csv", newline="") as f:
        last = list(csv.DictReader(f))[-1]
    sim = latdem.load_case(PLATE, overrides).build()
    sim.run()
    assert sim.steps_done == int(last["step"]) == 400
    # history.csv holds 17 significant digits: equal floats are equal bits.
    assert sim.wall_reaction("CD") == (float(last["CD_Rx"]), float(last["CD_Ry"]))
    assert sim.wall_reaction("AB") == (float(last["AB_Rx"]), float(last["AB_Ry"]))
    assert sim.external_work == float(last["external_work"])
    assert sim.kinetic_energy() == float(last["kinetic_energy"])


def test_arrays_view_the_state_without_copying_and_are_read_only():
    sim = latdem.load_case(PLATE, ["time.steps=50"]).build()
    u = sim.displacement
    address = u.__array_interface__["data"][0]
    assert u.shape == (sim.particle_count, 2) and u.dtype == np.float64
    assert not u.any()  # at rest at t = 0
    sim.step(20)
    # The same buffer, now holding the new state: the wall CD has moved.
    assert sim.displacement.__array_interface__["data"][0] == address
    assert np.abs(u).max() > 0.0
    assert sim.mass.shape == (sim.particle_count,)
    assert sim.spring_i.shape == sim.spring_j.shape == sim.stiffness.shape == (sim.spring_count,)
    # The springs' ends are neighbours about one spacing apart.
    x = sim.reference_position
    lengths = np.hypot(*(x[sim.spring_j] - x[sim.spring_i]).T)
    assert lengths.min() > 0.9 * lengths.max()
    for view in (sim.displacement, sim.velocity, sim.force, sim.reference_position, sim.mass, sim.stiffness):
        with pytest.raises(ValueError):
            view[0] = 1.0


def test_a_bad_case_raises_case_error_naming_key_file_and_line():
    text = Path(PLATE).read_text().replace("youngs_modulus = 17.1e9", "youngs_modulus = -5.0")
    line = next(n for n, l in enumerate(text.splitlines(), 1) if l.startswith("youngs_modulus"))
    with pytest.raises(latdem.CaseError) as caught:
        latdem.parse_case(text, "mine.toml")
    e = caught.value
    assert (e.key, e.file, e.line) == ("material.youngs_modulus", "mine.toml", line)
    assert "must be > 0" in e.message and str(e).startswith(f"mine.toml:{line}: material.youngs_modulus: ")
    # An override's error names the override.
    with pytest.raises(latdem.CaseError) as caught:
        latdem.load_case(PLATE, ["lattice.boundary=nonsense"])
    assert caught.value.key == "lattice.boundary" and caught.value.line is None
    assert caught.value.where == "--set lattice.boundary=nonsense"
    assert isinstance(caught.value, ValueError)
    with pytest.raises(KeyError):
        latdem.load_case(PLATE, ["time.steps=5"]).build().wall_reaction("no such wall")


def test_ctrl_c_stops_a_long_step_between_steps_with_the_state_intact():
    sim = latdem.load_case(PLATE, ["time.steps=10"]).build()
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        sim.step(10**12)
    timer.join()
    done = sim.steps_done
    assert 0 < done < 10**12
    assert sim.time == done * sim.dt
    assert np.isfinite(sim.displacement).all()
    sim.step(3)  # and it goes on
    assert sim.steps_done == done + 3


def test_run_calls_back_every_n_steps_and_stops_at_until():
    sim = latdem.load_case(PLATE, ["time.steps=100"]).build()
    seen = []
    sim.run(every=25, callback=lambda s: seen.append(s.steps_done))
    assert seen == [25, 50, 75, 100]
    sim.run(until=150 * sim.dt)
    assert sim.steps_done == 150
    with pytest.raises(ValueError):
        sim.run(callback=print)


def test_set_velocity_moves_a_node_sets_free_components_only():
    sim = latdem.load_case(PLATE, ["time.steps=10"]).build()
    held = np.concatenate([sim.node_set("left"), sim.node_set("right")])  # walls AB and CD hold both components
    top = sim.node_set("top")
    sim.set_velocity("top", (0.0, 1.5))
    v = sim.velocity
    assert (v[top[~np.isin(top, held)], 1] == 1.5).all()
    assert (v[top[np.isin(top, held)], 1] == 0.0).all()  # the walls fix uy: theirs stay
    with pytest.raises(ValueError):
        sim.set_velocity("top", (math.nan, 0.0))
    with pytest.raises(KeyError):
        sim.node_set("nowhere")


def test_threads_are_set_and_checked():
    # (The plate is below the particle count threads pay from, so both runs
    # step on one thread; the C++ suite checks the bits on several.)
    with pytest.raises(ValueError):
        latdem.set_threads(0)
    before = latdem.threads()
    runs = []
    for n in (1, 2):
        latdem.set_threads(n)
        assert latdem.threads() == n
        case = latdem.load_case(PLATE, ["time.steps=300"])
        sim = case.build()
        sim.run()
        runs.append(sim.displacement.copy())
        assert repr(sim).startswith(f"<latdem.Simulation: {sim.particle_count} particles, step 300 of 300")
    latdem.set_threads(before)
    assert np.array_equal(runs[0], runs[1])
    assert repr(case) == f"<latdem.Case {PLATE} with 1 overrides>"
