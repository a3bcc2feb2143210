"""What a script hooks into a run: a load whose factor is a Python function
of time, sampled once per history interval, is the same load as a [[loads]]
table through those samples, to the bit; breaks reach a callback after the
step they happen in; the setters refuse what would corrupt the state."""
import math

import numpy as np
import pytest

import latdem
from conftest import FRACTURE, FRACTURE_REDUCED, PLATE


def pulse(t):
    return math.sin(2.0e4 * math.pi * t) ** 2  # a 50 us period


def test_a_python_load_is_the_same_load_as_a_table_of_its_samples():
    overrides = ["time.steps=700", "output.history_interval=2.5e-6"]
    case = latdem.load_case(PLATE, overrides)
    calls = []
    case.add_load("top", (0.0, -40.0), lambda t: calls.append(t) or pulse(t))
    hooked = case.build()
    hooked.run()
    times = hooked.history()["time"]
    # Sampled at every history row's time, once each: the start, then each interval's end.
    assert calls == times.tolist()
    table = ", ".join(f"[{t!r}, {pulse(t)!r}]" for t in times)
    text = open(PLATE).read() + f'\n[[loads]]\nname = "P"\nnodes = "top"\nforce = [0.0, -40.0]\nfactor = [{table}]\n'
    tabled = latdem.parse_case(text, "tabled.toml", overrides).build()
    tabled.run()
    assert np.abs(hooked.displacement).max() > 0.0
    assert np.array_equal(hooked.displacement, tabled.displacement)
    assert hooked.external_work == tabled.external_work
    a, b = hooked.history(), tabled.history()
    assert all(a[k].tolist() == b[k].tolist() for k in b)


def test_a_load_hook_is_checked():
    case = latdem.load_case(PLATE, ["time.steps=10"])
    with pytest.raises(TypeError):
        case.add_load("top", (0.0, 1.0), 3.0)
    with pytest.raises(ValueError, match="finite"):
        case.add_load("top", (math.inf, 1.0), pulse)
    bad = case.copy()
    bad.add_load("nowhere", (0.0, 1.0), pulse)
    with pytest.raises(ValueError, match="no node set named 'nowhere'"):
        bad.build()
    nan = case.copy()
    nan.add_load("top", (0.0, 1.0), lambda t: math.nan if t > 0 else 0.0)
    with pytest.raises(ValueError, match="not finite"):
        nan.build().run()


def test_breaks_reach_the_callback_after_the_step_they_happen_in():
    sim = latdem.load_case(FRACTURE, FRACTURE_REDUCED).build()
    seen = []
    sim.on_break(lambda s, b: seen.append((s.steps_done, s.broken[b.spring], b)))
    sim.run()
    assert len(seen) == len(sim.breaks) == sim.broken_count > 0
    for (step, broken_then, b), logged in zip(seen, sim.breaks):
        assert b.time == logged.time and b.spring == logged.spring
        assert b.time == step * sim.dt  # the callback ran after the step that broke it ...
        assert broken_then == 1  # ... and saw it broken
        assert b.force > 0.0 and b.energy > 0.0
        x = sim.reference_position
        assert (b.x, b.y) == tuple(0.5 * (x[b.node_i] + x[b.node_j]))


def test_a_run_with_a_break_callback_has_the_bits_of_one_without():
    plain = latdem.load_case(FRACTURE, FRACTURE_REDUCED).build()
    plain.run()
    watched = latdem.load_case(FRACTURE, FRACTURE_REDUCED).build()
    watched.on_break(lambda s, b: None)
    watched.run()
    assert np.array_equal(plain.displacement, watched.displacement)
