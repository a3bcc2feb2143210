"""latdem.study: a list of overrides run on both cores, each run's summary a
row of the table, equal to the same case run alone."""
import numpy as np
import pytest

import latdem
from conftest import PLATE, comparable


def test_a_study_is_its_runs_side_by_side():
    nus = [0.1, 0.2, 0.3]
    runs = [["time.steps=800", f"material.poisson_ratio={nu}"] for nu in nus]
    table = latdem.study(PLATE, runs, threads=2, history=True)
    assert table["overrides"] == runs
    assert len(table["summary"]) == len(table["history"]) == 3
    for k, overrides in enumerate(runs):
        alone = latdem.load_case(PLATE, overrides).build()
        alone.run()
        assert comparable(table["summary"][k]) == comparable(alone.summary())
        assert table["probes.E.time_average.ux"][k] == alone.summary()["probes"]["E"]["time_average"]["ux"]
        assert table["history"][k]["AB_Rx"].tolist() == alone.history()["AB_Rx"].tolist()
    # A stiffer lateral coupling (larger nu) pushes E further: the paper's Fig. 5 trend.
    assert np.all(np.diff(np.abs(table["probes.E.time_average.ux"])) > 0)
    assert table["spring_model"] == ["k1", "k1", "k1"]


def test_a_bad_override_is_refused_before_anything_runs():
    with pytest.raises(latdem.CaseError) as caught:
        latdem.study(PLATE, [["time.steps=10"], ["material.poisson_ratio=2"]])
    assert caught.value.key == "material.poisson_ratio"
    hooked = latdem.load_case(PLATE)
    hooked.add_load("top", (0.0, 1.0), lambda t: 1.0)
    with pytest.raises(ValueError, match="hooks"):
        latdem.study(hooked, [[]])
