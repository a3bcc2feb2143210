"""The examples in examples/python run, reduced by their --small flag, and show what
they say they show: Fig. 5's models meet the FEM near nu = 1/3, where the
single-spring lattice's own Poisson's ratio is the material's; the crack
picture draws every break the run made."""
import re
import subprocess
import sys

from conftest import ROOT

EXAMPLES = ROOT / "examples/python"


def run_example(name, out, *flags):
    done = subprocess.run([sys.executable, str(EXAMPLES / name), str(out), *flags], check=True,
                          capture_output=True, text=True, timeout=300)
    assert out.stat().st_size > 10_000  # a figure, not an empty canvas
    return done.stdout


def test_fig5_poisson_sweep_meets_the_fem_near_one_third(tmp_path):
    printed = run_example("fig5_poisson_sweep.py", tmp_path / "fig5.png", "--small")
    u = {m: [float(v) for v in values.split(",")] for m, values in re.findall(r"(\w+):([-\d.,e+]+)", printed)}
    assert set(u) == {"k1", "k2", "normal_shear", "fem"} and all(len(v) == 5 for v in u.values())
    # (0.33, the paper's value, is not quite 1/3: within 3 % on this coarse lattice.)
    for model in ("k1", "k2", "normal_shear"):
        assert abs(u[model][-1] / u["fem"][-1] - 1.0) < 0.03, (model, u)
    # K2 = 3 nu K1 (Eq. 23) is 3.3 times softer at nu = 0.1: in these 3000 steps its slower
    # wave has barely moved E, the FEM's has (over the full run the averages meet, Fig. 5).
    assert abs(u["k2"][0]) < 0.5 * abs(u["fem"][0])


def test_crack_picture_draws_the_runs_breaks(tmp_path):
    # --set goes on top of --small, as latdem run's on the file: here 2 ms instead of its 2.5.
    printed = run_example("crack_picture.py", tmp_path / "crack.png", "--small", "--set", "time.end_time=2e-3")
    broken, end = re.match(r"(\d+) broken springs by t = ([\d.]+) ms", printed).groups()
    assert int(broken) > 100 and end == "2.00"
