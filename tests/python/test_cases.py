"""Cases in Python: read any key, change any key with the command line's
checks (a refusal leaves the case as it was), from a Python value or from
the TOML text --set takes, to runs bitwise the command line's; delete a key,
a table or an array's entry; and build a case from a dict that runs bitwise
like the file it came from."""
import csv
from pathlib import Path

import numpy as np
import pytest

import latdem
from conftest import FRACTURE, FRACTURE_REDUCED, PLATE, ROOT, read_history, run_cli


def test_keys_read_as_the_file_and_overrides_set_them():
    case = latdem.load_case(PLATE, ["time.steps=300"])
    assert case["material.youngs_modulus"] == 17.1e9
    assert case["walls[1].nodes"] == "right"
    assert case["time.steps"] == 300  # the override, not the file's end time
    assert "fracture.strength" not in case
    with pytest.raises(KeyError, match="latdem keys"):
        case["fracture.strength"]


def test_setting_a_key_is_checked_at_once_and_a_refusal_changes_nothing():
    case = latdem.load_case(PLATE)
    case["material.poisson_ratio"] = 0.25
    case["material.poisson_ratio"] = 0.2  # replaces the earlier assignment
    assert case.overrides == ["material.poisson_ratio=0.2"]
    with pytest.raises(latdem.CaseError) as caught:
        case["material.poisson_ratio"] = 0.7
    assert caught.value.key == "material.poisson_ratio"
    assert caught.value.where == "--set material.poisson_ratio=0.7"
    assert "(-1, 0.5)" in caught.value.message
    assert case["material.poisson_ratio"] == 0.2 and case.overrides == ["material.poisson_ratio=0.2"]
    with pytest.raises(latdem.CaseError, match="did you mean 'youngs_modulus'"):
        case["material.youngs_modulu"] = 1e9
    with pytest.raises(TypeError, match="material.density"):
        case["material.density"] = object()


def test_a_float_set_from_python_reaches_the_engine_unrounded():
    case = latdem.load_case(PLATE, ["time.steps=3"])
    nu = 1.0 / 3.0  # not a short decimal
    case["material.poisson_ratio"] = nu
    assert case["material.poisson_ratio"] == nu
    by_text = latdem.load_case(PLATE, ["time.steps=3", f"material.poisson_ratio={nu!r}"]).build()
    by_key = case.build()
    by_text.run()
    by_key.run()
    assert np.array_equal(by_text.displacement, by_key.displacement)


def test_a_case_from_a_dict_runs_bitwise_as_its_file():
    keys = latdem.load_case(PLATE, ["time.steps=200"]).to_dict()
    assert keys["plate"] == {"length": 0.4, "height": 0.1, "thickness": 0.01}
    from_dict = latdem.case_from_dict(keys).build()
    from_file = latdem.load_case(PLATE, ["time.steps=200"]).build()
    from_dict.run()
    from_file.run()
    assert np.array_equal(from_dict.displacement, from_file.displacement)
    assert from_dict.history()["CD_Rx"].tolist() == from_file.history()["CD_Rx"].tolist()


def test_a_bad_dict_names_its_key_path_and_the_line_of_to_toml():
    keys = latdem.load_case(PLATE).to_dict()
    keys["walls"][1]["ux"] = {"ramp": -1.0}  # a table where a function is expected
    with pytest.raises(latdem.CaseError) as caught:
        latdem.case_from_dict(keys)
    e = caught.value
    assert e.key.startswith("walls[1].ux") and e.file == "<dict>"
    text = latdem.case_from_dict(latdem.load_case(PLATE).to_dict()).to_toml().splitlines()
    assert text[0].startswith("title = ")
    del keys["walls"]
    keys["material"]["youngs_modulus"] = -1.0
    with pytest.raises(latdem.CaseError) as caught:
        latdem.case_from_dict(keys)
    lines = latdem.case_from_dict({**keys, "material": {**keys["material"], "youngs_modulus": 1.0}}).to_toml()
    assert lines.splitlines()[caught.value.line - 1].startswith("youngs_modulus")


def test_the_keys_are_the_loaders():
    keys = {(k["table"], k["name"]): k for k in latdem.keys()}
    assert keys["material", "poisson_ratio"]["allowed"] == "-1 < nu < 0.5"
    assert keys["walls[]", "nodes"]["default"] == "required"
    # Every key the plate sets is one the loader knows.
    case = latdem.load_case(PLATE).to_dict()
    for table, entries in case.items():
        if isinstance(entries, dict):
            assert all(("" if table == "title" else table, k) in keys for k in entries), table


# The reduced fracture plate (conftest's FRACTURE_REDUCED) in --set's words, a defect and
# [fracture] given whole as inline tables.
HOLE = {"kind": "hole", "centre": [0.2, 0.05196152422706632], "radius": 0.0167}
SETS = ["lattice.subdivisions=60", "lattice.rows=19",
        'defects[0]={ kind = "hole", centre = [0.2, 0.05196152422706632], radius = 0.0167 }',
        'fracture={ strength = 40e6, distribution = "homogeneous" }',
        "time.end_time=2.5e-3", "time.safety=0.1", "springs.kinematics=finite"]


def test_python_values_and_toml_text_run_bitwise_as_the_command_lines_set(tmp_path):
    cli = run_cli(FRACTURE, SETS, tmp_path / "cli")
    by_value = latdem.load_case(FRACTURE)
    by_value["lattice.subdivisions"] = 60
    by_value["lattice.rows"] = np.int64(19)  # numpy values as the Python values they hold
    by_value["defects[0]"] = HOLE  # a dict is an inline table: the whole entry
    by_value["fracture"] = {"strength": 40e6, "distribution": "homogeneous"}
    by_value["time.end_time"] = 2.5e-3
    by_value["time.safety"] = 0.1
    by_value["springs.kinematics"] = "finite"
    by_text = latdem.load_case(FRACTURE)
    for assignment in SETS[:4]:
        by_text.set(assignment)  # exactly as --set takes it
    for assignment in SETS[4:]:
        by_text.set(*assignment.split("=", 1))  # or key and value text apart
    assert by_text.overrides == SETS
    assert by_value.to_dict() == by_text.to_dict()
    for case, out in ((by_value, tmp_path / "value"), (by_text, tmp_path / "text")):
        sim = case.build(out=str(out))
        sim.run()
        assert sim.broken_count > 100  # the bits through breaks
        # Brittle springs: damaged is broken.
        assert np.array_equal(sim.damage, sim.broken.astype(float))
        for name in ("history.csv", "breaks.csv"):
            assert (out / name).read_bytes() == (cli / name).read_bytes(), (out, name)


def test_text_is_read_as_set_reads_it_and_a_str_value_is_a_string():
    case = latdem.load_case(FRACTURE)
    case.set("defects[0].centre", "[0.2, 0.06]")
    case.set("springs.model", "k2")  # not TOML: a string, as for --set
    case.set("output.dir", '"results/x"')
    assert case["defects[0].centre"] == [0.2, 0.06]
    assert case["springs.model"] == "k2" and case["output.dir"] == "results/x"
    # case[key] = "..." is always the string: the loader wants a point here.
    with pytest.raises(latdem.CaseError, match="got a string") as caught:
        case["defects[0].centre"] = "[0.2, 0.06]"
    assert caught.value.key == "defects[0].centre"
    assert case["defects[0].centre"] == [0.2, 0.06]


def test_setting_a_table_replaces_the_keys_set_inside_it():
    case = latdem.load_case(FRACTURE)
    case["fracture.strength"] = 1e6
    case["walls[1].uy"] = 0.0
    case["fracture"] = {"strength": 2e6, "distribution": "homogeneous"}
    assert case.overrides == ["walls[1].uy=0.0", 'fracture={ strength = 2000000.0, distribution = "homogeneous" }']
    case["fracture.strength"] = 3e6  # inside the table set: after it
    assert case["fracture"] == {"strength": 3e6, "distribution": "homogeneous"}


def test_deleting_fracture_gives_a_run_without_breaks():
    intact = latdem.load_case(FRACTURE, FRACTURE_REDUCED)
    case = intact.copy()
    del case["fracture"]
    assert "fracture" not in case and "fracture.strength" not in case
    assert case.overrides == [o for o in FRACTURE_REDUCED if not o.startswith("fracture.")]
    assert case.to_dict() == {k: v for k, v in intact.to_dict().items() if k != "fracture"}
    # The file's lines lose [fracture]'s and keep their numbers.
    file_lines = Path(FRACTURE).read_text().splitlines()
    lines = case.text.splitlines()
    assert len(lines) == len(file_lines) and "[fracture]" not in lines
    assert not any(line.startswith(("strength", "distribution")) for line in lines)
    assert all(line in ("", file_line) for line, file_line in zip(lines, file_lines))
    sim = case.build()
    sim.run()
    assert sim.broken_count == 0 and sim.breaks == [] and len(sim.capacity) == 0
    whole = intact.build()
    whole.run()
    assert whole.broken_count > 100 and whole.steps_done == sim.steps_done


def test_deleting_a_dotted_key_or_an_array_entry():
    case = latdem.load_case(PLATE, ["walls[1].uy=0.0", "walls[0].uy=0.0", "time.steps=10"])
    del case["lattice.boundary"]  # the loader's default applies: "paper" here too
    assert "lattice.boundary" not in case and "lattice.subdivisions" in case
    del case["walls[0]"]  # AB: CD is walls[0] now, its override with it
    assert case["walls[0].name"] == "CD" and "walls[1]" not in case
    assert case.overrides == ["walls[0].uy=0.0", "time.steps=10"]
    assert case.build().walls == ["CD"]
    del case["probes"]
    assert "probes" not in case
    # A deleted required key is refused, at the file's line, and the case is as it was.
    plate_line = Path(PLATE).read_text().splitlines().index("[plate]") + 1
    with pytest.raises(latdem.CaseError, match="missing key 'plate.length'") as caught:
        del case["plate.length"]
    assert caught.value.line == plate_line
    assert case["plate.length"] == 0.4


def test_deleting_inside_a_value_rewrites_the_case_as_its_to_toml():
    case = latdem.load_case(FRACTURE, ["time.safety=0.1"])
    case.set("fracture", '{ strength = 40e6, distribution = "gaussian", alpha = 0.2, seed = 7 }')
    before = case.to_dict()
    del case["fracture.seed"]  # inside a value an override gave
    del before["fracture"]["seed"]
    assert case.to_dict() == before and case.overrides == [] and case.text == case.to_toml()
    # Messages cite the lines of that text now.
    with pytest.raises(latdem.CaseError) as caught:
        del case["fracture.alpha"]
    assert case.text.splitlines()[caught.value.line - 1] == "[fracture]"


def test_bad_keys_and_values_raise_naming_the_key():
    case = latdem.load_case(FRACTURE)
    with pytest.raises(KeyError, match=r"'walls\[2\]' is not set"):
        del case["walls[2]"]
    with pytest.raises(KeyError, match="'fracture.seed' is not set"):
        del case["fracture.seed"]
    with pytest.raises(latdem.CaseError, match="bad array index"):
        del case["walls[x]"]
    with pytest.raises(latdem.CaseError, match=r"has no element \[3\]") as caught:
        case["defects[3].radius"] = 0.01
    assert caught.value.key == "defects[3].radius"
    with pytest.raises(latdem.CaseError, match="expected key=value"):
        case.set("material.poisson_ratio")
    with pytest.raises(latdem.CaseError) as caught:
        case.set("material.poisson_ratio", "0.7")
    assert caught.value.key == "material.poisson_ratio" and caught.value.where == "--set material.poisson_ratio=0.7"
    with pytest.raises(TypeError, match="'time.steps'.*del case"):
        case["time.steps"] = None
    with pytest.raises(TypeError, match="'fracture': a table's keys must be strings"):
        case["fracture"] = {1: 2.0}
    with pytest.raises(ValueError, match="'time.steps'.*64 bits"):
        case["time.steps"] = 2**70
    assert case.overrides == []


def test_softening_triangle_springs_report_their_damage(tmp_path):
    # cases/direct-tension-softening.toml pulled past its peak: every spring's
    # damage in [0, 1], 1 exactly where broken, some softening in between,
    # and what they dissipated in the fracture account.
    case = latdem.load_case(str(ROOT / "cases/direct-tension-softening.toml"))
    case.set("time.end_time=1.2e-3")
    sim = case.build(out=str(tmp_path / "out"))
    sim.run()
    d = sim.damage
    assert d.shape == sim.broken.shape
    assert ((d >= 0.0) & (d <= 1.0)).all()
    assert np.array_equal(d == 1.0, sim.broken == 1)
    assert ((d > 0.0) & (d < 1.0)).sum() > 10



def test_a_static_case_is_solved_when_built_and_is_the_command_lines(tmp_path):
    # solver = "static" (docs/statics.md): the equilibrium at the end time, its
    # steps done once built; the same bits as `latdem run`.
    overrides = ["solver=static", "time.steps=2000"]
    sim = latdem.load_case(PLATE, overrides).build()
    assert sim.steps_done == sim.planned_steps
    ab, cd = sim.wall_reaction("AB"), sim.wall_reaction("CD")
    assert abs(ab[0] + cd[0]) < 1e-9 * abs(ab[0]) and abs(ab[0]) > 1e3  # in balance, and loaded
    sim.run()  # nothing left to do
    assert sim.steps_done == sim.planned_steps
    history = sim.history()
    assert len(history["time"]) == 2
    cli = read_history(run_cli(PLATE, overrides, tmp_path / "cli"))
    assert history["CD_Rx"].tolist() == cli["CD_Rx"]


def test_a_sequentially_linear_analysis_steps_one_event_at_a_time_as_the_command_line(tmp_path):
    # solver = "static" with brittle [fracture] (docs/statics.md): each event
    # breaks one spring at the load that brings it to its capacity; stepped
    # from Python, the events and their bits are those of `latdem run`.
    case = ROOT / "cases" / "notched-beam-3pb-fracture.toml"
    overrides = ["solver=static", "time.damping=0", "stop.load_fraction=0.3"]
    sim = latdem.load_case(str(case), overrides).build()
    assert sim.steps_done == 0
    slit = int(sim.broken.sum())
    sim.next_event()
    assert sim.steps_done == 1 and len(sim.breaks) == 1
    first = sim.breaks[0]
    assert sim.broken[first.spring] == 1 and sim.broken.sum() == slit + 1  # the view shows the break
    sim.run()
    assert sim.stop_reason is not None and "load_fraction" in sim.stop_reason
    assert len(sim.breaks) == sim.steps_done
    cli_dir = run_cli(case, overrides, tmp_path / "cli")
    cli = read_history(cli_dir)
    history = sim.history()
    assert history["load_Ry"].tolist() == cli["load_Ry"]
    with open(cli_dir / "breaks.csv") as f:
        assert next(f) and next(f).split(",")[1] == str(first.spring)
    # events.csv: an event a row, history.csv's after its t = 0 row; the load
    # wall's displacement is the factor times its end time's (0.01 m/s down).
    with open(cli_dir / "events.csv", newline="") as f:
        events = list(csv.DictReader(f))
    assert len(events) == len(cli["time"]) - 1 == sim.steps_done
    end_time = float(events[0]["load_uy"]) / (-0.01 * float(events[0]["load_factor"]))
    for row in events:
        assert float(row["load_uy"]) == pytest.approx(-0.01 * end_time * float(row["load_factor"]), rel=1e-12)
        assert float(row["left_support_uy"]) == 0.0
    with pytest.raises(ValueError, match="not a sequentially linear analysis"):
        latdem.load_case(PLATE, []).build().next_event()


def test_softening_triangle_springs_step_a_tooth_an_event_as_the_command_line(tmp_path):
    # Softening triangle_springs in a sequentially linear analysis
    # (docs/statics.md, "Softening by saw-tooth"): an event takes one spring
    # to its next tooth, so its damage rises without a break, and the events
    # stepped from Python are `latdem run`'s, bit for bit.
    case = ROOT / "cases" / "notched-beam-3pb-fracture.toml"
    overrides = ["solver=static", "time.damping=0", "stop.load_fraction=0.3", "lattice.kind=random",
                 "lattice.seed=1", "springs.model=triangle_springs", "material.poisson_ratio=0.2",
                 "fracture.softening=linear", "fracture.tensile_strength=3e6", "fracture.teeth=5",
                 "defects[0].from=[0.225,-0.001]", "defects[0].to=[0.225,0.05]"]
    sim = latdem.load_case(str(case), overrides).build()
    slit = sim.broken.astype(bool)
    sim.next_event()
    assert sim.steps_done == 1 and len(sim.breaks) == 0
    softened = (sim.damage > 0) & ~slit
    assert softened.sum() == 1  # one spring, on its second tooth
    assert 0.0 < sim.damage[softened][0] < 1.0
    sim.run()
    assert sim.stop_reason is not None and "load_fraction" in sim.stop_reason
    assert sim.steps_done > 2 * len(sim.breaks) > 0
    cli = read_history(run_cli(case, overrides, tmp_path / "cli"))
    assert sim.history()["load_Ry"].tolist() == cli["load_Ry"]
