"""[stop] from Python: a run ends where its specimen has failed, as the
command line's does - same step, same rows, status "stopped" and the reason."""
import os
import subprocess

import latdem
from conftest import FRACTURE, FRACTURE_REDUCED, read_history, read_summary


def test_a_stopped_python_run_ends_at_the_command_lines_step_with_its_rows(tmp_path):
    overrides = FRACTURE_REDUCED + ["stop.breaks=40", "output.vtu=false"]
    out = tmp_path / "cli"
    subprocess.run([os.environ["LATDEM_BINARY"], "run", FRACTURE, "-q", "--threads", "1", "--out", str(out),
                    *[a for o in overrides for a in ("--set", o)]], check=True)
    cli = read_summary(out)
    assert cli["status"] == "stopped" and "40 springs have broken" in cli["stop_reason"]
    sim = latdem.load_case(FRACTURE, overrides).build()
    sim.run()
    assert sim.steps_done == cli["steps"] < sim.planned_steps
    assert sim.stop_reason == cli["stop_reason"]
    summary = sim.summary()
    assert summary["status"] == "stopped"
    rows = sim.history()
    history = read_history(out)
    for column in history:
        assert list(rows[column]) == history[column], column
    # Stepping on past the stop is the caller's choice, and it goes on.
    sim.step(10)
    assert sim.steps_done == cli["steps"] + 10
