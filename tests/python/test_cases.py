"""Cases in Python: read any key, change any key with the command line's
checks (a refusal leaves the case as it was), and build a case from a dict
that runs bitwise like the file it came from."""
import numpy as np
import pytest

import latdem
from conftest import PLATE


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
