"""The plot and table tools (tools/*.py) on every kind of run latdem writes:
each fracture input ([fracture] strength, tensile_strength, fracture_energy,
linear softening) on the hex and the random lattice, a slit, a specimen under
loads alone, and elastic runs of the lattice and of the FEM.

Each run is made once per module. Each tool runs on it as a user runs it, a
subprocess on matplotlib's Agg backend, two at a time for the two cores, and
must exit 0 and write non-empty PNGs; the tools that compare runs
(plot_history, plot_fracture, summarize_runs) take them all in one call. What the pictures say is checked
through the functions that write their words, on the same runs."""
import concurrent.futures
import json
import os
import shutil
import subprocess
import sys

import pytest

from conftest import FRACTURE, FRACTURE_REDUCED, PLATE, ROOT

TOOLS = ROOT / "tools"
sys.path.insert(0, str(TOOLS))
import run_info  # noqa: E402

CASES = ROOT / "cases"
# The direct-tension bar on 420 random particles, its top pulled at 1 m/s: it breaks within 30 us.
TENSION_BAR = (CASES / "direct-tension.toml",
               ["lattice.spacing=0.004", "time.end_time=1e-3", "walls[1].uy={velocity=1.0, end_displacement=1.0}"])
# Griffith's centre-cracked plate at half size on 11000 particles: the slit's tips run (0.6 s).
CENTRE_CRACK = (CASES / "griffith-centre-crack.toml",
                ["lattice.spacing=0.001", "plate.length=0.1", "plate.height=0.1",
                 "defects[0].from=[0.04, 0.0500259]", "defects[0].to=[0.06, 0.0500259]",
                 "walls[1].uy={velocity=0.5, end_displacement=1.0}", "time.end_time=0.5e-3",
                 "output.snapshot_interval=2.5e-4"])
# The branching glass plate on 4600 particles: tractions, no wall at all.
LOADED_GLASS = (CASES / "crack-branching-glass.toml",
                ["lattice.spacing=0.001", "defects[0].to=[0.05, 0.0200268]", "time.end_time=30e-6",
                 "output.vtu=true", "output.snapshot_interval=15e-6"])

RUNS = {
    "hex-strength": (FRACTURE, FRACTURE_REDUCED),
    "hex-tensile-strength": (FRACTURE, FRACTURE_REDUCED + ["fracture={tensile_strength=40e6}"]),
    "hex-fracture-energy": CENTRE_CRACK,
    "hex-softening": (FRACTURE, FRACTURE_REDUCED
                      + ['fracture={strength=30e6, softening="linear", fracture_energy=200.0}']),
    "hex-loads-alone": LOADED_GLASS,
    "random-tensile-strength": TENSION_BAR,
    "random-strength": (TENSION_BAR[0], TENSION_BAR[1] + ["fracture={strength=3e6}"]),
    "random-fracture-energy": (TENSION_BAR[0], TENSION_BAR[1] + ["fracture={fracture_energy=20.0}"]),
    # Refused while softening springs are central springs alone and the random
    # lattice takes triangle_springs only: skipped with latdem's reason until then.
    "random-softening": (TENSION_BAR[0], TENSION_BAR[1]
                         + ['fracture={strength=3e6, softening="linear", fracture_energy=100.0}']),
    "elastic": (PLATE, ["time.steps=3000"]),
    "elastic-fem": (PLATE, ["time.steps=3000", 'solver="fem"']),
}
FRACTURE_RUNS = [name for name in RUNS if not name.startswith("elastic")]

# What strength_text must say of each run's resolved case.
STRENGTH_WORDS = {
    "hex-strength": "σ0 = 40 MPa",
    "hex-tensile-strength": "f_t = 40 MPa",
    "hex-fracture-energy": "G_F = 40 J/m²",
    "hex-softening": "σ0 = 30 MPa, linear softening to G_F = 200 J/m²",
    "hex-loads-alone": "G_F = 3.8 J/m²",
    "random-tensile-strength": "f_t = 3 MPa",
    "random-strength": "σ0 = 3 MPa",
    "random-fracture-energy": "G_F = 20 J/m²",
    "random-softening": "σ0 = 3 MPa, linear softening to G_F = 100 J/m²",
}


def two_at_a_time(jobs):
    """{key: CompletedProcess} of the commands {key: argv}, run two at a time (the machine's cores)."""
    env = dict(os.environ, MPLBACKEND="Agg")

    def run(argv):
        return subprocess.run([str(a) for a in argv], capture_output=True, text=True, env=env)

    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        futures = {key: pool.submit(run, argv) for key, argv in jobs.items()}
        return {key: f.result() for key, f in futures.items()}


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """{name: run folder, or latdem's stderr where it refuses the case}."""
    root = tmp_path_factory.mktemp("runs")
    jobs = {name: [os.environ["LATDEM_BINARY"], "run", case, "-q", "--threads", "1", "--out", root / name,
                   *[a for o in overrides for a in ("--set", o)]]
            for name, (case, overrides) in RUNS.items()}
    made = {}
    for name, done in two_at_a_time(jobs).items():
        if done.returncode == 2 and "error" in done.stderr:
            made[name] = done.stderr.strip()  # an input latdem refuses: no run to plot
        else:
            assert done.returncode == 0, f"{name}: latdem exited {done.returncode}\n{done.stderr}"
            made[name] = root / name
    return made


def run_dir(runs, name):
    if isinstance(runs[name], str):
        pytest.skip(f"latdem refuses {name}: {runs[name]}")
    return runs[name]


def old_form_copy(folder, target):
    """The run as latdem wrote it before null tip speeds: peak_crack_speed 0, no note, no front_speed."""
    shutil.copytree(folder, target, ignore=shutil.ignore_patterns("vtu", "*.pvd"))
    summary = json.loads((target / "summary.json").read_text())
    cracks = summary["fracture"]["cracks"]
    cracks["peak_crack_speed"] = cracks["peak_crack_speed_over_rayleigh"] = 0.0
    for key in ("peak_crack_speed_note", "front_speed", "front_speed_note"):
        cracks.pop(key, None)
    (target / "summary.json").write_text(json.dumps(summary))
    return target


def tool(name, *args):
    return [sys.executable, TOOLS / name, *args]


# Each tool on each run it applies to: (tool, run) -> (argv, the PNGs it must write) for runs and an output folder.
def tool_calls(runs, out):
    present = {name: d for name, d in runs.items() if not isinstance(d, str)}
    fracture = [d for name, d in present.items() if name in FRACTURE_RUNS]
    calls = {}
    for name, d in present.items():
        if name in FRACTURE_RUNS:
            calls["plot_cracks", name] = (tool("plot_cracks.py", d, out / f"cracks-{name}"),
                                          [f"cracks-{name}/cracks-time.png", f"cracks-{name}/crack-speed.png"])
        calls["plot_specimen", name] = (tool("plot_specimen.py", d, out / f"specimen-{name}.png"),
                                        [f"specimen-{name}.png"])
    # The tools that compare runs, on all of them at once (plot_history also on one, titled by its own facts).
    calls["plot_history", "all"] = (tool("plot_history.py", out / "history-all.png", *present.values()),
                                    ["history-all.png"])
    calls["plot_history", "random-tensile-strength"] = (
        tool("plot_history.py", out / "history-bar.png", present["random-tensile-strength"]), ["history-bar.png"])
    calls["plot_fracture", "all fracture runs"] = (
        tool("plot_fracture.py", out / "fracture", *fracture, "--times", "2e-5"),
        ["fracture/fig8-reaction-and-breaks.png"] + [f"fracture/cracks-{d.name}-20us.png" for d in fracture])
    calls["summarize_runs", "all"] = (tool("summarize_runs.py", *present.values()), [])
    calls["summarize_runs", "elastic"] = (tool("summarize_runs.py", "--elastic", present["random-tensile-strength"],
                                               present["elastic"], present["elastic-fem"]), [])
    old = old_form_copy(present["random-tensile-strength"], out / "old-form")
    calls["plot_cracks", "old-form summary"] = (tool("plot_cracks.py", old, out / "cracks-old"),
                                                ["cracks-old/crack-speed.png"])
    return calls


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    """A study of the reduced fracture plate with a tensile strength: each model's runs, no plots."""
    root = tmp_path_factory.mktemp("study")
    overrides = FRACTURE_REDUCED + ["fracture={tensile_strength=40e6}"]
    (root / "study.toml").write_text(f'case = "{FRACTURE}"\npoisson_ratios = [0.33]\nmodels = ["k1", "k2"]\n'
                                     f"set = {json.dumps(overrides)}\n")
    subprocess.run([os.environ["LATDEM_BINARY"], "study", root / "study.toml", "--out", root / "out",
                    "--no-plots", "-j", "2"], check=True, capture_output=True)
    return root / "out"


@pytest.fixture(scope="module")
def plotted(runs, study, tmp_path_factory):
    """(output folder, {(tool, run): (CompletedProcess, PNGs)}) of every tool call."""
    out = tmp_path_factory.mktemp("plots")
    calls = tool_calls(runs, out)
    calls["plot_study", "tensile-strength study"] = (tool("plot_study.py", study),
                                                     [study / "figures/fig4-uE-histories.png"])
    done = two_at_a_time({key: argv for key, (argv, _) in calls.items()})
    return out, {key: (done[key], pngs) for key, (_, pngs) in calls.items()}


TOOL_RUNS = ([("plot_cracks", n) for n in FRACTURE_RUNS] + [("plot_specimen", n) for n in RUNS]
             + [("plot_history", "all"), ("plot_history", "random-tensile-strength"),
                ("plot_fracture", "all fracture runs"), ("summarize_runs", "all"), ("summarize_runs", "elastic"),
                ("plot_cracks", "old-form summary"), ("plot_study", "tensile-strength study")])


@pytest.mark.parametrize("tool_name, run_name", TOOL_RUNS, ids=[f"{t}-{r}" for t, r in TOOL_RUNS])
def test_the_tool_exits_0_and_writes_its_pictures(plotted, runs, tool_name, run_name):
    if run_name in runs:
        run_dir(runs, run_name)
    out, results = plotted
    done, pngs = results[tool_name, run_name]
    assert done.returncode == 0, f"{tool_name} on {run_name}:\n{done.stderr}"
    for png in pngs:
        path = out / png
        assert path.exists() and path.stat().st_size > 5000, f"{tool_name} on {run_name}: {png} missing or empty"


def test_the_crack_tools_refuse_an_elastic_run_in_words(runs, tmp_path):
    elastic = runs["elastic"]
    refused = two_at_a_time({"plot_cracks.py": tool("plot_cracks.py", elastic, tmp_path / "cracks"),
                             "plot_fracture.py": tool("plot_fracture.py", tmp_path / "fracture", elastic)})
    for name, done in refused.items():
        assert done.returncode != 0 and "Traceback" not in done.stderr, f"{name}:\n{done.stderr}"
        assert "not a" in done.stderr and "fracture" in done.stderr, done.stderr
        assert not list(tmp_path.iterdir()), f"{name} left files behind"


@pytest.mark.parametrize("name", FRACTURE_RUNS)
def test_strength_text_names_the_input_the_run_was_given(runs, name):
    case = run_info.read_case(run_dir(runs, name))
    assert run_info.strength_text(case) == STRENGTH_WORDS[name]
    assert run_info.fracture_label(case) == f"homogeneous, {STRENGTH_WORDS[name]}"


@pytest.mark.parametrize("fracture, words", [
    ({"tensile_strength": 3e6, "distribution": "weibull", "weibull_modulus": 10}, "Weibull f_t = 3 MPa, m = 10"),
    ({"tensile_strength": 3e6, "distribution": "gaussian", "alpha": 0.2, "standard_deviation": 3e5},
     "f_t = 3 MPa, Gaussian sd 0.3 MPa"),
    ({"fracture_energy": 100.0, "distribution": "gaussian", "alpha": 0.2},
     "G_F = 100 J/m², Gaussian factor within ±20 %"),
    ({"strength": 15e6, "softening": "linear", "softening_length": 5e-5},
     "σ0 = 15 MPa, linear softening over 0.05 mm"),
    ({"strength": 62.5e6, "softening": "none"}, "σ0 = 62.5 MPa"),
], ids=["weibull f_t", "gaussian f_t", "gaussian G_F", "softening length", "brittle"])
def test_strength_text_of_each_distribution_and_softening(fracture, words):
    assert run_info.strength_text({"fracture": fracture}) == words


def test_summarize_runs_names_what_each_capacity_comes_from(plotted):
    table = plotted[1]["summarize_runs", "all"][0].stdout
    for words in ("sigma_0 40 MPa", "f_t 40 MPa", "f_t 3 MPa", "G_F 40 J/m^2", "G_F 20 J/m^2",
                  "linear, G_F 200 J/m^2", "no [fracture]"):
        assert words in table, f"{words!r} not in\n{table}"
    # The bar is pulled in y: its elastic table gives the bottom's R_y, not an empty R_x.
    assert "R_bottom,y end" in plotted[1]["summarize_runs", "elastic"][0].stdout


@pytest.mark.parametrize("name", FRACTURE_RUNS)
def test_the_crack_speed_picture_says_why_no_tip_speed_was_measured(runs, name):
    import plot_cracks
    folder = run_dir(runs, name)
    cracks = json.loads((folder / "summary.json").read_text())["fracture"]["cracks"]
    title = plot_cracks.speed_title(cracks, plot_cracks.tip_speeds(folder),
                                    plot_cracks.read_csv(folder / "breaks.csv"))
    if cracks["peak_crack_speed"] is None:
        why = cracks["peak_crack_speed_note"].removeprefix("not measured:").removesuffix("; see front_speed").strip()
        assert title == f"tip speed not measured ({why})"
    else:
        assert title is None  # the tips' speeds are drawn, the peak in the title


def test_an_old_summary_with_a_tip_speed_of_0_reads_as_not_measured(plotted):
    import plot_cracks
    folder = plotted[0] / "old-form"
    cracks = json.loads((folder / "summary.json").read_text())["fracture"]["cracks"]
    title = plot_cracks.speed_title(cracks, plot_cracks.tip_speeds(folder), plot_cracks.read_csv(folder / "breaks.csv"))
    assert title == "tip speed not measured (no crack tip ran long enough to fill its speed window)"


def test_some_run_measures_a_tip_speed_so_both_panels_are_drawn(runs):
    # The centre crack's tips run 16 advances: its picture has the tip-speed panel too.
    summary = json.loads((run_dir(runs, "hex-fracture-energy") / "summary.json").read_text())
    assert summary["fracture"]["cracks"]["peak_crack_speed"] is not None


@pytest.mark.parametrize("name", FRACTURE_RUNS)
def test_the_front_reach_drawn_is_the_one_latdem_measures(runs, name):
    """The reach curve comes from crack.csv in the tool; where latdem measured the
    front's speed too (summary.json's front_speed), the tool's fit of that curve is it."""
    import plot_cracks
    folder = run_dir(runs, name)
    cracks = json.loads((folder / "summary.json").read_text())["fracture"]["cracks"]
    rows = plot_cracks.front_rows(folder, cracks)
    assert rows, "springs broke, so some crack has a front"
    fit = plot_cracks.fit_front_speed(*plot_cracks.front_reach(rows))
    front = cracks.get("front_speed")
    if fit is None or not isinstance(front, dict):
        pytest.skip("no front speed to compare: the breaks span too few steps, or latdem measured none")
    assert fit[0] == pytest.approx(front["speed"], rel=1e-6)


def test_plot_history_plots_each_wall_along_the_direction_it_loads(runs):
    import plot_history
    bar, plate, glass = (run_dir(runs, n) for n in ("random-tensile-strength", "hex-strength", "hex-loads-alone"))

    def columns(folder):
        return [c for c, _, _ in plot_history.history_panels([plot_history.read_history(folder)],
                                                             [run_info.read_case(folder)])]
    # The bar is pulled in y at its top and held at its bottom: both walls' R_y.
    assert columns(bar) == ["bottom_Ry", "top_Ry", "broken_springs"]
    # The paper's plate: AB held while CD pushes in x, and the probe E.
    assert columns(plate) == ["E_ux", "E_uy", "AB_Rx", "CD_Rx", "broken_springs"]
    assert columns(glass) == ["broken_springs"]  # tractions alone: no wall to plot


def test_plot_fracture_signs_the_reaction_as_the_load_the_wall_carries(runs):
    import plot_fracture
    bar = plot_fracture.Run(run_dir(runs, "random-tensile-strength"), "")
    plate = plot_fracture.Run(run_dir(runs, "hex-strength"), "")
    assert plot_fracture.default_wall([bar]) == "bottom"
    assert plot_fracture.default_wall([plate]) == "AB"
    _, axis, kind = plot_fracture.wall_reaction(bar, "bottom", plot_fracture.read_csv(bar.dir / "history.csv"))
    assert (axis, kind) == ("y", "tensile")
    _, axis, kind = plot_fracture.wall_reaction(plate, "AB", plot_fracture.read_csv(plate.dir / "history.csv"))
    assert (axis, kind) == ("x", "compressive")


def test_plot_fracture_draws_the_random_lattice_own_springs(runs):
    import plot_fracture
    folder = run_dir(runs, "random-tensile-strength")
    lattice = plot_fracture.Lattice(plot_fracture.Run(folder, ""))
    assert len(lattice.springs) == json.loads((folder / "summary.json").read_text())["lattice"]["springs"]


def test_plot_specimen_scales_its_colours_to_the_material(runs):
    """The bar's f_t is 3 MPa; the triangles across its crack read E times the
    opening, thousands of MPa, and must not set the scale."""
    import plot_specimen
    folder = run_dir(runs, "random-tensile-strength")
    snapshot = sorted((folder / "vtu").glob("triangles_*.vtu"))[-1]
    last = plot_specimen.read_vtu(snapshot)
    cracked = plot_specimen.cracked_triangles(snapshot, last["connectivity"].reshape(-1, 3))
    assert cracked.any()
    strength = plot_specimen.material_strength(run_info.read_case(folder))
    assert strength == ("f_t", 3.0)
    limit = plot_specimen.colour_limit(last["max_principal_stress"][~cracked] / 1e6, strength)
    assert 0 < limit <= strength[1]
    # The first snapshot, all zeros, is scaled to the strength.
    assert plot_specimen.colour_limit(last["max_principal_stress"][:0], strength) == 3.0
