"""A run's records from Python are the command line's: every history row
and the summary equal history.csv and summary.json to the bit, a run given a
folder writes the same files, and a checkpoint resumes bitwise."""
import numpy as np
import pytest

import latdem
from conftest import FRACTURE, FRACTURE_REDUCED, PLATE, comparable, read_history, read_summary, run_cli


@pytest.mark.parametrize("case, overrides", [(PLATE, ["time.steps=600"]), (FRACTURE, FRACTURE_REDUCED)],
                         ids=["plate", "fracture"])
def test_history_and_summary_are_the_command_lines(tmp_path, case, overrides):
    cli = run_cli(case, overrides, tmp_path / "cli")
    sim = latdem.load_case(case, overrides).build()
    sim.run()
    history = sim.history()
    expected = read_history(cli)
    assert list(history) == list(expected) == sim.history_columns
    for column, values in expected.items():
        assert history[column].tolist() == values, column
    assert comparable(sim.summary()) == comparable(read_summary(cli))


def test_a_run_given_a_folder_writes_the_command_lines_files(tmp_path):
    overrides = FRACTURE_REDUCED + ["output.snapshot_interval=1e-3"]
    cli = run_cli(FRACTURE, overrides, tmp_path / "cli")
    sim = latdem.load_case(FRACTURE, overrides).build(out=str(tmp_path / "py"))
    sim.run()
    sim.summary()
    for name in ("history.csv", "breaks.csv", "crack.csv", "particles.csv", "resolved-case.toml",
                 "particles.pvd", "vtu/springs_000002.vtu"):
        # resolved-case.toml names its folder: the same once that is said the same way.
        if name == "resolved-case.toml":
            assert (tmp_path / "py" / name).read_text().replace(str(tmp_path / "py"), "OUT") == \
                (cli / name).read_text().replace(str(cli), "OUT")
            continue
        assert (tmp_path / "py" / name).read_bytes() == (cli / name).read_bytes(), name
    # A folder some other program wrote is not overwritten.
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine" / "notes.txt").write_text("keep me")
    with pytest.raises(latdem.CaseError, match="no latdem run wrote"):
        latdem.load_case(PLATE).build(out=str(tmp_path / "mine"))
    assert (tmp_path / "mine" / "notes.txt").read_text() == "keep me"


@pytest.mark.parametrize("case, overrides, stop", [(PLATE, ["time.steps=500"], 173),
                                                   (FRACTURE, FRACTURE_REDUCED, 6000)], ids=["plate", "fracture"])
def test_a_checkpoint_resumes_bitwise(tmp_path, case, overrides, stop):
    whole = latdem.load_case(case, overrides).build()
    whole.run()
    first = latdem.load_case(case, overrides).build()
    first.step(stop)
    path = first.save_checkpoint(str(tmp_path / "state.lck"))
    del first
    resumed = latdem.load_case(case, overrides).build(resume=path)
    assert resumed.steps_done == stop
    resumed.run()
    assert resumed.steps_done == whole.steps_done
    assert np.array_equal(resumed.displacement, whole.displacement)
    assert np.array_equal(resumed.broken, whole.broken)
    a, b = resumed.history(), whole.history()
    assert all(a[k].tolist() == b[k].tolist() for k in b)
    assert comparable(resumed.summary()) == {**comparable(whole.summary()), "resumed_from_step": stop}
    # Another case's checkpoint is refused.
    with pytest.raises(ValueError, match="another case"):
        latdem.load_case(case, overrides + ["material.density=2600.0"]).build(resume=path)


def test_a_run_folder_resumes_from_its_newest_checkpoint(tmp_path):
    overrides = ["time.steps=400"]
    cli = run_cli(PLATE, overrides, tmp_path / "cli")
    sim = latdem.load_case(PLATE, overrides).build(out=str(tmp_path / "py"))
    sim.step(250)
    sim.save_checkpoint()
    del sim
    resumed = latdem.load_case(PLATE, overrides).build(resume=str(tmp_path / "py"))
    resumed.run()
    assert (tmp_path / "py" / "history.csv").read_bytes() == (cli / "history.csv").read_bytes()
