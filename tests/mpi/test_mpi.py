"""mpirun -np N latdem run as a specification: on any number of ranks the
run is bitwise the serial one (history.csv, breaks.csv, crack.csv,
summary.json less its wall time, the VTU snapshots: one piece per rank
under a .pvtu, read with VTK's own readers, which ParaView uses), with breaks across the
ranks' boundaries, area terms, edge couplings, a random lattice and loads; a run resumes on
another number of ranks with the same bits; bad input and too many ranks are
refused once, by rank 0, with exit 2 on every rank. Run by ctest (mpi.pytest)
with LATDEM_BINARY set to bin/latdem. Small lattices: CI has two cores."""
import json
import re
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOXML import vtkXMLPUnstructuredGridReader, vtkXMLUnstructuredGridReader

ROOT = Path(__file__).resolve().parents[2]
LATDEM = os.environ.get("LATDEM_BINARY", str(ROOT / "build/bin/latdem"))
PLATE = ROOT / "cases/plate-elastic.toml"
FRACTURE = ROOT / "cases/plate-fracture-homogeneous.toml"
RANDOM = ROOT / "cases/plate-elastic-random.toml"
FRACTURE_REDUCED = ["lattice.subdivisions=60", "lattice.rows=19", "defects[0].radius=0.0167",
                    "defects[0].centre=[0.2, 0.05196152422706632]", "fracture.strength=40e6",
                    "time.end_time=2.5e-3", "time.safety=0.1"]
HETEROGENEOUS = ROOT / "cases/plate-fracture-heterogeneous.toml"
MESH_BEAM = ROOT / "cases/notched-beam-3pb-mesh.toml"
DIRECT_TENSION_SOFTENING = ROOT / "cases/direct-tension-softening.toml"
GRIFFITH = ROOT / "cases/griffith-centre-crack.toml"
# The centre crack on a coarse random lattice with triangle springs, a low G_F: a slit, 245 breaks from its tips.
GRIFFITH_RANDOM = ["lattice.kind=random", "lattice.seed=3", "springs.model=triangle_springs", "lattice.spacing=3e-3",
                   "fracture.fracture_energy=10", "time.end_time=4e-3"]
# The heterogeneous plate without its hole (windows take no defects yet), weak enough to break all over.
WINDOW_FRACTURE = ["lattice.subdivisions=60", "lattice.rows=19", "fracture.strength=12e6", "time.end_time=2.5e-3",
                   "time.safety=0.1"]
# More ranks than cores: let a waiting rank give its core away instead of spinning.
ENV = {**os.environ, "OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1",
       "OMPI_MCA_mpi_yield_when_idle": "1", "OMPI_MCA_rmaps_base_oversubscribe": "1", "OMP_NUM_THREADS": "1"}


def sets(overrides):
    return [a for o in overrides for a in ("--set", o)]


def latdem(args, ranks=None, check=True):
    command = ([LATDEM] if ranks is None else ["mpirun", "-np", str(ranks), LATDEM]) + [str(a) for a in args]
    done = subprocess.run(command, env=ENV, capture_output=True, text=True, timeout=600)
    if check and done.returncode != 0:
        raise AssertionError(f"{command} exited {done.returncode}:\n{done.stdout}\n{done.stderr}")
    return done


def read_vtu(path):
    """Points, connectivity, offsets, point data and cell data of a .vtu or a .pvtu (its pieces merged)."""
    reader = vtkXMLPUnstructuredGridReader() if path.suffix == ".pvtu" else vtkXMLUnstructuredGridReader()
    reader.SetFileName(str(path))
    reader.Update()
    grid = reader.GetOutput()
    cells = grid.GetCells()
    data = lambda d: {d.GetArrayName(k): vtk_to_numpy(d.GetArray(k)) for k in range(d.GetNumberOfArrays())}
    return (vtk_to_numpy(grid.GetPoints().GetData()), vtk_to_numpy(cells.GetConnectivityArray()),
            vtk_to_numpy(cells.GetOffsetsArray()), data(grid.GetPointData()), data(grid.GetCellData()))


def same_snapshot(serial_vtu, parallel_pvtu):
    """The pieces hold the serial file's cells in its order, each with the same points and the same data, bit for
    bit (a piece repeats the points of its cells' other ends, so points are compared cell by cell)."""
    points, connectivity, offsets, point_data, cell_data = read_vtu(serial_vtu)
    p_points, p_connectivity, p_offsets, p_point_data, p_cell_data = read_vtu(parallel_pvtu)
    assert np.array_equal(offsets, p_offsets)
    assert cell_data.keys() == p_cell_data.keys() and point_data.keys() == p_point_data.keys()
    for name in cell_data:
        assert np.array_equal(cell_data[name], p_cell_data[name]), name
    assert np.array_equal(points[connectivity], p_points[p_connectivity])
    for name in point_data:
        assert np.array_equal(point_data[name][connectivity], p_point_data[name][p_connectivity]), name


def same_snapshots_whole_or_in_pieces(serial_vtus, run):
    """Each serial snapshot is in the run's folder byte for byte, or in pieces with the same bits."""
    for v in serial_vtus:
        kept = run / "vtu" / v.name
        if kept.exists():
            assert kept.read_bytes() == v.read_bytes()
        else:
            same_snapshot(v, run / "vtu" / (v.stem + ".pvtu"))


def same_results(serial, parallel):
    for name in ("history.csv", "breaks.csv", "crack.csv"):
        if (serial / name).exists():
            assert (parallel / name).read_bytes() == (serial / name).read_bytes(), name
    drop = ("wall_time_s", "particle_steps_per_second", "threads", "threads_available", "ranks", "memory")
    a, b = (json.loads((d / "summary.json").read_text()) for d in (serial, parallel))
    assert {k: v for k, v in a.items() if k not in drop} == {k: v for k, v in b.items() if k not in drop}
    pieces = any((parallel / "vtu").glob("*.pvtu"))  # not on one rank: that is one process
    for v in sorted((serial / "vtu").glob("*.vtu")):
        if pieces:
            same_snapshot(v, parallel / "vtu" / (v.stem + ".pvtu"))
        else:
            assert (parallel / "vtu" / v.name).read_bytes() == v.read_bytes(), v.name
    for pvd in serial.glob("*.pvd"):
        assert (parallel / pvd.name).read_text() == pvd.read_text().replace(".vtu", ".pvtu" if pieces else ".vtu")


def without_defects(case, tmp_path):
    """The case with its [[defects]] tables left out."""
    kept, skipping = [], False
    for line in case.read_text().splitlines():
        if line.startswith("["):
            skipping = line.strip() == "[[defects]]"
        if not skipping:
            kept.append(line)
    path = tmp_path / f"{case.stem}-no-defects.toml"
    path.write_text("\n".join(kept) + "\n")
    return path


def memory_line(stdout):
    return next(l for l in stdout.splitlines() if l.startswith("memory"))


def run_both(tmp_path, case, overrides, ranks):
    serial, parallel = tmp_path / "serial", tmp_path / f"np{ranks}"
    latdem(["run", case, "-q", "--out", serial, *sets(overrides)])
    latdem(["run", case, "-q", "--out", parallel, *sets(overrides)], ranks=ranks)
    return serial, parallel


@pytest.mark.parametrize("ranks", [1, 2, 3, 4])
def test_the_elastic_plate_is_bitwise_the_serial_run_on_any_ranks(tmp_path, ranks):
    serial, parallel = run_both(tmp_path, PLATE, ["time.steps=3000", "output.snapshot_interval=2e-5"], ranks)
    same_results(serial, parallel)
    assert len(list((serial / "vtu").glob("particles_*.vtu"))) >= 4
    # One piece per rank, each of its own particles only: together the whole lattice once.
    if ranks > 1:
        pieces = sorted((parallel / "vtu").glob("particles_000001_p*.vtu"))
        assert len(pieces) == ranks
        counts = [len(read_vtu(p)[0]) for p in pieces]
        assert sum(counts) == len(read_vtu(serial / "vtu/particles_000001.vtu")[0])
        assert max(counts) < 0.6 * sum(counts)


@pytest.mark.parametrize("ranks", [2, 3])
def test_a_fracture_run_breaks_across_the_ranks_boundaries_bitwise(tmp_path, ranks):
    # The paper's plate with its hole: each rank builds its rows less the hole's particles.
    serial, parallel = run_both(tmp_path, FRACTURE, FRACTURE_REDUCED, ranks)
    same_results(serial, parallel)
    rows = (serial / "breaks.csv").read_text().splitlines()[1:]
    ys = [float(r.split(",")[5]) for r in rows]
    # Breaks all over the plate's height: in every rank's slab of rows.
    assert len(ys) > 500 and min(ys) < 0.02 and max(ys) > 0.08


def test_softening_springs_are_bitwise_the_serial_run(tmp_path):
    # Linear softening: the crossing springs' peak elongations are kept alike on both ranks beside them.
    overrides = FRACTURE_REDUCED + ["fracture.softening=linear", "fracture.softening_length=2e-5"]
    serial, parallel = run_both(tmp_path, FRACTURE, overrides, 2)
    same_results(serial, parallel)
    assert len((serial / "breaks.csv").read_text().splitlines()) > 100


@pytest.mark.parametrize("ranks", [2, 3])
def test_viscous_damping_is_bitwise_the_serial_run(tmp_path, ranks):
    # Its power, 2 c E_kin, summed every step through the ranks in turn, in the serial order.
    serial, parallel = run_both(tmp_path, PLATE, ["time.steps=3000", "time.damping=2000.0"], ranks)
    same_results(serial, parallel)
    history = (serial / "history.csv").read_text().splitlines()
    damping_work = float(history[-1].split(",")[history[0].split(",").index("damping_work")])
    assert damping_work > 0.0


@pytest.mark.parametrize("model, kinematics", [("central_area", "finite"), ("triangle_springs", "finite"),
                                               ("triangle_springs", "small")])
def test_triangle_terms_with_breaks_across_the_ranks_boundaries_are_bitwise_the_serial_run(tmp_path, model,
                                                                                          kinematics):
    # A crossing's triangles read edges that the inside passes beside it may just have broken, on the other
    # rank: their flags travel with the halo. A broken edge takes its triangle's couplings with it, measured by
    # the rank of the triangle's lowest particle, which may hold the edge in its halo row alone (windows).
    # triangle_springs take the triangles' elements: a halo row's spring may be recorded by the rank below,
    # whose log must name it by the whole lattice's id (its window's springs are not one range there).
    overrides = FRACTURE_REDUCED + [f"springs.model={model}", "material.poisson_ratio=0.25",
                                    f"springs.kinematics={kinematics}"]
    serial, parallel = run_both(tmp_path, FRACTURE, overrides, 3)
    same_results(serial, parallel)
    ys = [float(r.split(",")[5]) for r in (serial / "breaks.csv").read_text().splitlines()[1:]]
    assert len(ys) > 500 and min(ys) < 0.02 and max(ys) > 0.08


@pytest.mark.parametrize("kinematics, ranks", [("finite", 2), ("finite", 3), ("small", 2), ("small", 3)])
def test_a_random_lattice_breaking_is_bitwise_the_serial_run(tmp_path, kinematics, ranks):
    # Finite: the indexed pass, the broken flags of the springs a crossing's region shares with the inside passes
    # travel. Small: the triangles' elements, each edge deciding its spring's break from its own h, no flags sent,
    # one edge recording it (in the lowest pass, which the rank owning that pass holds with all its edges).
    serial, parallel = run_both(tmp_path, RANDOM, ["fracture.strength=5e6", "time.end_time=4e-4",
                                                   f"springs.kinematics={kinematics}"], ranks)
    same_results(serial, parallel)
    assert len((serial / "breaks.csv").read_text().splitlines()) > 1000


@pytest.mark.parametrize("kinematics, ranks", [("small", 2), ("finite", 3)])
def test_the_fem_is_bitwise_the_serial_run(tmp_path, kinematics, ranks):
    # Each rank computes the elements with a particle of its own, adding to its own particles only, in the
    # elements' order; the reactions, probes and energy are summed from each rank's terms in the serial order.
    overrides = ["solver=fem", f"springs.kinematics={kinematics}", "time.steps=3000",
                 "output.snapshot_interval=2e-5"]
    serial, parallel = run_both(tmp_path, PLATE, overrides, ranks)
    same_results(serial, parallel)
    assert len(list((parallel / "vtu").glob("triangles_*.pvtu"))) >= 4


def test_the_fem_on_a_random_lattice_is_bitwise_the_serial_run(tmp_path):
    serial, parallel = run_both(tmp_path, RANDOM, ["solver=fem", "time.end_time=1e-4"], 2)
    same_results(serial, parallel)


def test_the_fem_with_loads_and_damping_resumes_on_other_ranks_bitwise(tmp_path):
    case = tmp_path / "loaded.toml"
    case.write_text(PLATE.read_text() + '\n[[loads]]\nname = "T"\nnodes = "right"\ntraction = [0.0, 2.0e5]\n')
    overrides = ["solver=fem", "time.steps=3000", "time.damping=2000.0"]
    serial = tmp_path / "serial"
    latdem(["run", case, "-q", "--out", serial, *sets(overrides)])
    run = tmp_path / "run"
    latdem(["run", case, "-q", "--out", run, "--checkpoint-every", "1000", *sets(overrides)], ranks=3)
    done = latdem(["run", "--resume", run, "-q"], ranks=2)
    assert "resumed from step 2000" in done.stdout
    assert (run / "history.csv").read_bytes() == (serial / "history.csv").read_bytes()


def test_area_terms_are_bitwise_the_serial_run(tmp_path):
    serial, parallel = run_both(tmp_path, PLATE, ["time.steps=1500", "springs.model=central_area",
                                                  "material.poisson_ratio=0.25"], 2)
    same_results(serial, parallel)


@pytest.mark.parametrize("ranks", [2, 3])
def test_a_random_lattice_is_bitwise_the_serial_run(tmp_path, ranks):
    # The indexed pass: each crossing also reads what the inside passes beside it measured.
    serial, parallel = run_both(tmp_path, RANDOM, ["time.end_time=1e-4"], ranks)
    same_results(serial, parallel)


@pytest.mark.parametrize("case, overrides", [
    (PLATE, ["lattice.subdivisions=470", "time.steps=150"]),
    (RANDOM, ["lattice.spacing=0.88e-3", "time.end_time=1e-5"]),
    # A wall at 20 m/s into a weak random lattice: breaks in every thread's bands.
    (RANDOM, ["lattice.spacing=0.88e-3", "time.end_time=3e-5", "fracture.strength=5e6",
              "walls[1].ux={ velocity = -20.0, end_displacement = -2.0e-3 }"]),
    (RANDOM, ["lattice.spacing=0.88e-3", "time.end_time=3e-5", "fracture.strength=5e6", "springs.kinematics=small",
              "walls[1].ux={ velocity = -20.0, end_displacement = -2.0e-3 }"]),
    # The holed plate's windows, a wall at 20 m/s into weak springs: breaks in every thread's bands.
    (FRACTURE, ["lattice.subdivisions=470", "lattice.rows=137", "fracture.strength=5e6", "time.safety=0.1",
                "time.end_time=3e-5", "walls[1].ux={ velocity = -20.0, end_displacement = -2.0e-3 }"]),
], ids=["plate-63k", "random-65k", "random-65k-breaking", "random-65k-breaking-elements", "holed-plate-63k-breaking"])
def test_threads_within_ranks_are_bitwise_the_serial_run(tmp_path, case, overrides):
    # More than the 30 000 particles a rank uses threads from: each rank sweeps its bands on 2 threads.
    serial, parallel = tmp_path / "serial", tmp_path / "np2x2"
    latdem(["run", case, "-q", "--threads", "1", "--out", serial, *sets(overrides)])
    env_threads = {**ENV, "OMP_NUM_THREADS": "2"}
    done = subprocess.run(["mpirun", "-np", "2", LATDEM, "run", str(case), "--threads", "2", "--out", str(parallel),
                           *sets(overrides)], env=env_threads, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    assert "mpi         2 ranks" in done.stdout
    # After the run, rank 0 alone says how long the ranks waited on each other.
    assert done.stdout.count("a rank waited at most") == 1, done.stdout
    assert json.loads((parallel / "summary.json").read_text())["threads"] == 2
    same_results(serial, parallel)


def test_triangle_springs_on_the_hex_lattice_are_bitwise_the_serial_run(tmp_path):
    # The edge couplings of the crossing triangles, across the ranks' boundaries.
    serial, parallel = run_both(tmp_path, PLATE, ["time.steps=1500", "springs.model=triangle_springs",
                                                  "material.poisson_ratio=0.25"], 3)
    same_results(serial, parallel)


def test_loads_and_a_traction_spanning_ranks_are_bitwise_the_serial_run(tmp_path):
    # A traction on the right edge, which every rank's slab meets, is nodal forces from the edges' lengths.
    case = tmp_path / "loaded.toml"
    case.write_text(PLATE.read_text() + '\n[[loads]]\nname = "P"\nnodes = "top"\nforce = [0.0, -50.0]\n'
                    'factor = [[0.0, 0.0], [1.0e-4, 1.0]]\n\n[[loads]]\nname = "S"\nnodes = "left"\n'
                    'force = [0.0, 20.0]\n\n[[loads]]\nname = "T"\nnodes = "right"\ntraction = [0.0, 2.0e5]\n')
    serial, parallel = run_both(tmp_path, case, ["time.steps=1500"], 3)
    same_results(serial, parallel)


SOFTENING_BAR = ROOT / "cases/direct-tension-softening.toml"
# The bar pulled at 0.5 m/s (its wave softens it at once), with weak zones
# across the slab boundaries of 2 and 3 ranks (y = 40 mm; 27 and 53 mm).
SOFTENING_BAR_FAST = ["lattice.spacing=4e-3", "time.end_time=0.3e-3",
                      "walls[1].uy={ velocity = 0.5, end_displacement = 1.0 }",
                      'defects=[{ kind = "weak_zone", box = { min = [0.0, 0.034], max = [0.040, 0.046] }, '
                      'factor = 0.5 }, { kind = "weak_zone", box = { min = [0.0, 0.050], max = [0.040, 0.058] }, '
                      'factor = 0.6 }]']


def test_softening_triangle_springs_resume_on_other_ranks_bitwise(tmp_path):
    # Each rank's piece keeps its own springs' peaks and onsets; on resume every
    # rank has every spring's, and the scales its passes read follow from them.
    serial = tmp_path / "serial"
    latdem(["run", SOFTENING_BAR, "-q", "--out", serial, *sets(SOFTENING_BAR_FAST)])
    breaks = (serial / "breaks.csv").read_text().splitlines()[1:]
    ys = [float(r.split(",")[5]) for r in breaks]
    assert len(ys) >= 3 and all(0.03 < y < 0.05 for y in ys)  # in the weak zone across the 2 ranks' boundary
    for first, then in ((2, 3), (3, None)):
        run = tmp_path / f"from-{first}-on-{then}"
        latdem(["run", SOFTENING_BAR, "-q", "--out", run, "--checkpoint-every", "400", *sets(SOFTENING_BAR_FAST)],
               ranks=first)
        done = latdem(["run", "--resume", run, "-q"], ranks=then)
        assert "resumed from step 800" in done.stdout  # of 875
        for name in ("history.csv", "breaks.csv", "crack.csv"):
            assert (run / name).read_bytes() == (serial / name).read_bytes(), (first, then, name)


@pytest.mark.parametrize("ranks,kinematics", [(2, "small"), (3, "small"), (3, "finite")])
def test_softening_triangle_springs_on_the_hex_plate_run_on_windows_bitwise(tmp_path, ranks, kinematics):
    # Each rank builds its window from one more row on each side, so its springs' onsets are calibrated on
    # both their triangles; it updates its own springs (those the elements name), and the ranks share the
    # scales that changed by the whole lattice's ids.
    text = without_defects(HETEROGENEOUS, tmp_path).read_text()
    text = text.replace("strength = 250.0e6", 'tensile_strength = 4e6\nfracture_energy = 100.0\nsoftening = "linear"')
    case = tmp_path / "softening-windows.toml"
    case.write_text(text)
    # CD pulled at 5 m/s: the plate softens and breaks near it.
    overrides = ["lattice.subdivisions=60", "lattice.rows=19", "time.end_time=1e-3", "time.safety=0.1",
                 "springs.model=triangle_springs", "material.poisson_ratio=0.25", f"springs.kinematics={kinematics}",
                 "walls[1].ux={ velocity = 5.0, end_displacement = 1.0 }"]
    serial, parallel = tmp_path / "serial", tmp_path / f"np{ranks}"
    latdem(["run", case, "-q", "--out", serial, *sets(overrides)])
    done = latdem(["run", case, "--out", parallel, *sets(overrides)], ranks=ranks)
    assert "each rank holds its window" in memory_line(done.stdout)
    same_results(serial, parallel)
    assert len((serial / "breaks.csv").read_text().splitlines()) > 10
    # Stopped on these windows while springs soften and break (steps 31-123), resumed on others: each rank
    # reads its window's peaks and onsets.
    short = overrides + ["time.end_time=3e-5"]  # 153 steps
    whole, run = tmp_path / "serial-short", tmp_path / f"from-{ranks}"
    latdem(["run", case, "-q", "--out", whole, *sets(short)])
    latdem(["run", case, "-q", "--out", run, "--checkpoint-every", "80", *sets(short)], ranks=ranks)
    resumed = latdem(["run", "--resume", run, "-q"], ranks=5 - ranks)
    assert "resumed from step 80" in resumed.stdout, resumed.stdout
    breaks = (whole / "breaks.csv").read_text().splitlines()[1:]
    assert any(float(r.split(",")[0]) > 80 * 1.9e-7 for r in breaks)  # some after the checkpoint
    for name in ("history.csv", "breaks.csv", "crack.csv"):
        assert (run / name).read_bytes() == (whole / name).read_bytes(), name


def test_a_run_resumes_on_another_number_of_ranks_bitwise(tmp_path):
    overrides = FRACTURE_REDUCED
    serial = tmp_path / "serial"
    latdem(["run", FRACTURE, "-q", "--out", serial, *sets(overrides)])
    run = tmp_path / "run"
    latdem(["run", FRACTURE, "-q", "--out", run, "--checkpoint-every", "4000", *sets(overrides)], ranks=2)
    checkpoints = sorted((run / "checkpoints").glob("checkpoint-*.lck"))
    assert [c.name for c in checkpoints] == ["checkpoint-000000004000.lck", "checkpoint-000000008000.lck"]
    # Each rank wrote its own piece of each: its particles' and springs' state, about half the lattice's.
    pieces = sorted((run / "checkpoints").glob("checkpoint-000000008000.rank-*.lcp"))
    assert [p.name for p in pieces] == ["checkpoint-000000008000.rank-00000.lcp",
                                        "checkpoint-000000008000.rank-00001.lcp"]
    sizes = [p.stat().st_size for p in pieces]
    assert max(sizes) < 0.6 * sum(sizes)
    # The newest checkpoint is step 8000: three ranks go on from there, cutting the files back to it.
    done = latdem(["run", "--resume", run, "-q"], ranks=3)
    assert "resumed from step 8000" in done.stdout
    # Its summary says where it came from and that it resumed; the rest is the serial run's.
    summary = json.loads((run / "summary.json").read_text())
    assert summary["resumed_from_step"] == 8000
    summary.update(resumed_from_step=None, case=json.loads((serial / "summary.json").read_text())["case"])
    (run / "summary.json").write_text(json.dumps(summary))
    same_results(serial, run)


def test_checkpoints_in_pieces_resume_on_one_process_and_whole_ones_on_ranks(tmp_path):
    serial = tmp_path / "serial"
    latdem(["run", FRACTURE, "-q", "--out", serial, *sets(FRACTURE_REDUCED)])
    # 2 ranks -> one process, and one process -> 2 ranks: the same bits as the run never stopped.
    for first, then in ((2, None), (None, 2)):
        run = tmp_path / f"from-{first}"
        latdem(["run", FRACTURE, "-q", "--out", run, "--checkpoint-every", "5000", *sets(FRACTURE_REDUCED)],
               ranks=first)
        done = latdem(["run", "--resume", run, "-q"], ranks=then)
        assert "resumed from step 10000" in done.stdout
        for name in ("history.csv", "breaks.csv", "crack.csv"):
            assert (run / name).read_bytes() == (serial / name).read_bytes(), name
        # The snapshots before step 10000 are as the first part wrote them, whole or in pieces; the PVD lists both.
        listed = (run / "particles.pvd").read_text()
        assert ".pvtu" in listed and '.vtu"' in listed
        same_snapshots_whole_or_in_pieces(sorted((serial / "vtu").glob("particles_*.vtu")), run)


def test_a_checkpoint_missing_a_piece_is_passed_over_for_the_one_before(tmp_path):
    run = tmp_path / "run"
    latdem(["run", FRACTURE, "-q", "--out", run, "--checkpoint-every", "4000", *sets(FRACTURE_REDUCED)], ranks=2)
    (run / "checkpoints/checkpoint-000000008000.rank-00001.lcp").unlink()
    done = latdem(["run", "--resume", run, "-q"], ranks=2)
    assert "resumed from step 4000" in done.stdout
    assert "checkpoint-000000008000.lck: its piece checkpoint-000000008000.rank-00001.lcp is missing" in done.stderr


def test_finer_bands_allow_more_ranks_with_the_bits_of_the_same_bands_serially(tmp_path):
    # 9 rows: 4 bands of 2 rows at most; lattice.bands = 4 asks for them all (the default, rows / 64 = 0 -> 2
    # rows a band, is the same here), so 4 ranks run; the serial run with the same bands has the same bits.
    overrides = ["lattice.rows=9", "lattice.bands=4", "time.steps=800"]
    serial, parallel = run_both(tmp_path, PLATE, overrides, 4)
    same_results(serial, parallel)
    refused = latdem(["run", PLATE, "-q", "--out", tmp_path / "x", *sets(overrides)], ranks=5, check=False)
    assert refused.returncode == 2 and "5 ranks for a lattice of 4 slabs" in refused.stderr
    assert "bands = 4" in (parallel / "resolved-case.toml").read_text()


def test_a_blow_up_is_found_by_the_rank_it_happens_on_and_reported_as_one_process_would(tmp_path):
    # A wall flung at 1e5 m/s toward 100 m: the ranks look at their own particles, agree, and report the first.
    overrides = ["lattice.subdivisions=24", "time.steps=20000",
                 "walls[1].ux={ velocity = 1.0e5, end_displacement = 100.0 }"]
    serial, parallel = tmp_path / "serial", tmp_path / "np2"
    runs = [latdem(["run", PLATE, "-q", "--out", d, *sets(overrides)], ranks=n, check=False)
            for d, n in ((serial, None), (parallel, 2))]
    assert [r.returncode for r in runs] == [3, 3]
    assert runs[1].stderr.count("blew up at step") == 1, runs[1].stderr
    assert (parallel / "blowup.json").read_bytes() == (serial / "blowup.json").read_bytes()
    assert (parallel / "history.csv").read_bytes() == (serial / "history.csv").read_bytes()


def test_bad_input_is_refused_once_with_exit_2_on_every_rank(tmp_path):
    done = latdem(["run", PLATE, "-q", "--out", tmp_path / "x", "--set", "material.poisson_ratio=0.7"], ranks=3,
                  check=False)
    assert done.returncode == 2
    assert done.stderr.count("material.poisson_ratio: must be") == 1, done.stderr
    assert not (tmp_path / "x").exists()


def test_a_command_line_error_is_printed_once_and_a_small_case_says_it_runs_faster_on_one_process(tmp_path):
    done = latdem(["run", PLATE, "--bogus"], ranks=3, check=False)
    assert done.returncode == 2
    assert done.stderr.count("The following argument was not expected: --bogus") == 1, done.stderr
    # 4681 particles on 2 ranks: fewer than 10 000 a rank, a step's halo costs more than half its work.
    small = latdem(["run", PLATE, "-q", "--out", tmp_path / "small", "--set", "time.steps=100"], ranks=2)
    assert small.stderr.count("will likely run slower on 2 ranks than on one process") == 1, small.stderr
    summary = json.loads((tmp_path / "small/summary.json").read_text())
    assert summary["ranks"] == 2
    serial = latdem(["run", PLATE, "-q", "--out", tmp_path / "serial", "--set", "time.steps=100"])
    assert json.loads((tmp_path / "serial/summary.json").read_text())["ranks"] == 1
    assert "slower" not in serial.stderr


def test_more_ranks_than_slabs_is_a_clear_error(tmp_path):
    # 5 rows make two bands of at least two rows: two slabs at most.
    done = latdem(["run", PLATE, "-q", "--out", tmp_path / "x", "--set", "lattice.rows=5"], ranks=3, check=False)
    assert done.returncode == 2
    assert done.stderr.count("3 ranks for a lattice of 2 slabs") == 1, done.stderr
    assert not (tmp_path / "x").exists()


def test_a_killed_rank_stops_the_job_and_resume_continues_bitwise(tmp_path):
    import signal
    import time
    serial = tmp_path / "serial"
    latdem(["run", PLATE, "-q", "--out", serial])
    run = tmp_path / "run"
    job = subprocess.Popen(["mpirun", "-np", "2", LATDEM, "run", str(PLATE), "-q", "--out", str(run),
                            "--checkpoint-every", "5000"], env=ENV, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           text=True)
    deadline = time.monotonic() + 120
    while not list((run / "checkpoints").glob("*.lck")) and time.monotonic() < deadline and job.poll() is None:
        time.sleep(0.01)
    ranks = subprocess.run(["pgrep", "-P", str(job.pid)], capture_output=True, text=True).stdout.split()
    assert job.poll() is None and len(ranks) == 2, "the run ended before a checkpoint could be awaited"
    os.kill(int(ranks[-1]), signal.SIGKILL)
    _, err = job.communicate(timeout=120)
    assert job.returncode != 0
    assert "exited on signal 9" in err  # mpirun's word: the whole job stopped
    done = latdem(["run", "--resume", run, "-q"], ranks=3)
    assert "resumed from step" in done.stdout
    assert (run / "history.csv").read_bytes() == (serial / "history.csv").read_bytes()


@pytest.mark.parametrize("solver", ["dem", "fem"])
def test_each_rank_builds_and_holds_only_its_window_of_the_plate(tmp_path, solver):
    # The plate's rows are built rank by rank: each holds its slab and a row of each neighbour's, never the whole;
    # the FEM's elements and masses too (test_the_fem_is_bitwise_the_serial_run has their bits).
    done = latdem(["run", PLATE, "--out", tmp_path / "np3", "--set", "time.steps=300", "--set", f"solver={solver}"],
                  ranks=3)
    line = next(l for l in done.stdout.splitlines() if l.startswith("memory"))
    held, whole = (int(w) for w in line.split("at most ")[1].split(" particles")[0].split(" of the "))
    assert whole == json.loads((tmp_path / "np3/summary.json").read_text())["lattice"]["particles"]
    assert held < 0.45 * whole, line


def test_windows_resume_on_other_ranks_and_from_one_process_bitwise(tmp_path):
    # Damped, so that every step sums the kinetic energy through the ranks' windows.
    overrides = ["time.steps=4000", "time.damping=2000.0", "output.snapshot_interval=4e-5"]
    serial = tmp_path / "serial"
    latdem(["run", PLATE, "-q", "--out", serial, *sets(overrides)])
    for first, then in ((2, 3), (3, None), (None, 2)):
        run = tmp_path / f"from-{first}-on-{then}"
        latdem(["run", PLATE, "-q", "--out", run, "--checkpoint-every", "1500", *sets(overrides)], ranks=first)
        done = latdem(["run", "--resume", run, "-q"], ranks=then)
        assert "resumed from step 3000" in done.stdout
        assert (run / "history.csv").read_bytes() == (serial / "history.csv").read_bytes()
        same_snapshots_whole_or_in_pieces(sorted((serial / "vtu").glob("particles_*.vtu"))[-2:], run)


def test_an_interrupted_window_run_sums_its_elastic_energy_over_the_ranks(tmp_path):
    # Stopped between history rows, the summary's elastic energy is summed from each rank's own springs and
    # triangles in one process's order; a serial run to the same step has it from its last force pass (the same
    # terms in another order: equal to round-off).
    import signal
    import time
    # A history row every 1009 steps: the stop, at a multiple of 64 steps before step 64 x 1009, is between rows.
    overrides = ["springs.model=central_area", "output.history_interval=4.578842e-05"]
    run = tmp_path / "run"
    job = subprocess.Popen(["mpirun", "-np", "2", LATDEM, "run", str(PLATE), "-q", "--out", str(run),
                            *sets(overrides)], env=ENV, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while (not (run / "history.csv").exists() or len((run / "history.csv").read_text().splitlines()) < 3) \
            and time.monotonic() < deadline and job.poll() is None:
        time.sleep(0.01)
    rank0 = min(int(p) for p in subprocess.run(["pgrep", "-P", str(job.pid)], capture_output=True,
                                                text=True).stdout.split())
    os.kill(rank0, signal.SIGTERM)
    out, err = job.communicate(timeout=120)
    assert job.returncode == 0, err
    summary = json.loads((run / "summary.json").read_text())
    assert summary["status"] == "interrupted"
    steps = summary["steps"]
    assert steps % 64 == 0 and steps % 1009 != 0 and steps < 44069
    serial = tmp_path / "serial"
    latdem(["run", PLATE, "-q", "--out", serial, *sets(overrides), "--set", f"time.steps={steps}"])
    expected = json.loads((serial / "summary.json").read_text())["energy"]["elastic"]
    assert summary["energy"]["elastic"] == pytest.approx(expected, rel=1e-12)
    assert expected > 0


def test_ranks_reading_their_windows_agree_on_a_checkpoint_when_one_finds_its_piece_damaged(tmp_path):
    # On 3 ranks, rank 0 reads only the lower piece of a 2-rank checkpoint; rank 2 reads the upper one, damaged:
    # all three go back to the checkpoint before, and say why once.
    overrides = ["time.steps=4000"]
    serial = tmp_path / "serial"
    latdem(["run", PLATE, "-q", "--out", serial, *sets(overrides)])
    run = tmp_path / "run"
    latdem(["run", PLATE, "-q", "--out", run, "--checkpoint-every", "1500", *sets(overrides)], ranks=2)
    piece = run / "checkpoints/checkpoint-000000003000.rank-00001.lcp"
    piece.write_bytes(piece.read_bytes()[:-100])
    done = latdem(["run", "--resume", run, "-q"], ranks=3)
    assert "resumed from step 1500" in done.stdout
    assert done.stderr.count("skipped checkpoint-000000003000.lck: checkpoint-000000003000.rank-00001.lcp") == 1, \
        done.stderr
    assert (run / "history.csv").read_bytes() == (serial / "history.csv").read_bytes()


def test_windows_start_from_a_displaced_wall_with_a_traction_bitwise(tmp_path):
    # The reactions of t = 0 come from the start's forces, before any step: each band's from its owner. A
    # traction's weights on a window are its own particles' (a window's cut rows look like a boundary).
    case = tmp_path / "displaced.toml"
    case.write_text(PLATE.read_text() + '\n[[loads]]\nname = "T"\nnodes = "right"\ntraction = [0.0, 2.0e5]\n')
    overrides = ["time.steps=600", "walls[1].ux=1.0e-6"]
    serial = tmp_path / "serial"
    latdem(["run", case, "-q", "--out", serial, *sets(overrides)])
    done = latdem(["run", case, "--out", tmp_path / "np3", *sets(overrides)], ranks=3)
    assert "each rank holds its window" in done.stdout
    rows = (serial / "history.csv").read_text().splitlines()
    assert float(rows[1].split(",")[6]) != 0.0  # CD_Rx at t = 0
    same_results(serial, tmp_path / "np3")


def test_windows_find_boxes_circles_initial_velocities_and_probes_as_one_process(tmp_path):
    # Sets by coordinates on each window, velocities given to a box across the ranks (the later set winning
    # where they overlap), and probes whose nearest particle is on another rank's slab than the point.
    case = tmp_path / "sets.toml"
    text = PLATE.read_text().replace("[[probes]]", '[node_sets]\nimpactor = { box = { min = [0.15, 0.02], max = '
                                     '[0.25, 0.08] } }\ncore = { circle = { centre = [0.2, 0.05], radius = 0.01 } }\n'
                                     'floor = "bottom"\n\n[[probes]]', 1)
    text += ('\n[[probes]]\nname = "C"\nat = [0.2, 0.051]\non = "core"\n\n[[probes]]\nname = "F"\nat = [0.13, 0.09]\n'
             'on = "floor"\n\n[[initial_velocities]]\nnodes = "impactor"\nvelocity = [0.0, -5.0]\n\n'
             '[[initial_velocities]]\nnodes = "core"\nvelocity = [1.0, 0.0]\n')
    case.write_text(text)
    serial = tmp_path / "serial"
    latdem(["run", case, "-q", "--out", serial, "--set", "time.steps=800"])
    done = latdem(["run", case, "--out", tmp_path / "np3", "--set", "time.steps=800"], ranks=3)
    assert "each rank holds its window" in done.stdout
    assert json.loads((serial / "summary.json").read_text())["energy"]["kinetic"] > 0
    same_results(serial, tmp_path / "np3")


def test_a_window_resume_without_a_checkpoint_is_refused_once_naming_the_folder_once(tmp_path):
    run = tmp_path / "run"
    latdem(["run", PLATE, "-q", "--out", run, "--set", "time.steps=100"], ranks=2)
    done = latdem(["run", "--resume", run, "-q"], ranks=2, check=False)
    assert done.returncode == 2
    assert done.stderr.count(f"latdem: error: {run}: no usable checkpoint in {run / 'checkpoints'}") == 1, done.stderr


@pytest.mark.parametrize("ranks", [2, 3])
def test_windows_break_across_the_ranks_boundaries_bitwise(tmp_path, ranks):
    # Strengths drawn by the whole lattice's spring id on each window; the break log, breaks.csv's ends and
    # midpoints and the crack tracker's neighbourhoods in the whole lattice's ids, from its closed form.
    case = without_defects(HETEROGENEOUS, tmp_path)
    serial = tmp_path / "serial"
    latdem(["run", case, "-q", "--out", serial, *sets(WINDOW_FRACTURE)])
    parallel = tmp_path / f"np{ranks}"
    done = latdem(["run", case, "--out", parallel, *sets(WINDOW_FRACTURE)], ranks=ranks)
    line = memory_line(done.stdout)
    assert "each rank holds its window" in line
    held, whole = (int(w) for w in line.split("at most ")[1].split(" particles")[0].split(" of the "))
    assert held < (0.6 if ranks == 2 else 0.5) * whole, line  # a slab of 19 / ranks rows and two halo rows
    same_results(serial, parallel)
    assert (parallel / "particles.csv").read_bytes() == (serial / "particles.csv").read_bytes()
    ys = [float(r.split(",")[5]) for r in (serial / "breaks.csv").read_text().splitlines()[1:]]
    assert len(ys) > 1000 and min(ys) < 0.02 and max(ys) > 0.08
    cracks = json.loads((serial / "summary.json").read_text())["fracture"]["cracks"]
    assert len(cracks["cracks"]) > 5 and cracks["tips"] > 100


@pytest.mark.parametrize("overrides", [
    ["springs.model=central_area", "material.poisson_ratio=0.25", "fracture.strength=6e6"],
    ["fracture.softening=linear", "fracture.softening_length=1e-5", "fracture.strength=6e6"],
    ["springs.model=triangle_springs", "material.poisson_ratio=0.25", "fracture.strength=3e6"],
    # Small kinematics: the triangles' elements, breaking per edge on each window.
    ["springs.model=triangle_springs", "material.poisson_ratio=0.25", "fracture.strength=1.5e6",
     "springs.kinematics=small"],
], ids=["central_area", "softening", "triangle_springs", "triangle_springs-elements"])
def test_windows_break_bitwise_with_area_terms_softening_and_edge_couplings(tmp_path, overrides):
    # Area terms read their edges' broken flags across the windows' edges; softening springs keep their peak
    # elongations on both ranks beside a crossing; a break releases its triangles' couplings, each measured by
    # the rank of its lowest particle, which may hold the broken edge in its halo row alone.
    case = without_defects(HETEROGENEOUS, tmp_path)
    serial, parallel = run_both(tmp_path, case, WINDOW_FRACTURE + overrides, 3)
    same_results(serial, parallel)
    # Small kinematics breaks fewer: no fragment's rotation stretches its neighbours.
    assert len((serial / "breaks.csv").read_text().splitlines()) > (500 if "springs.kinematics=small" in overrides
                                                                     else 1000)


@pytest.mark.parametrize("overrides", [[], ["springs.model=triangle_springs", "material.poisson_ratio=0.25",
                                              "fracture.strength=3e6"]], ids=["k1", "triangle_springs"])
def test_breaking_windows_resume_on_other_ranks_and_from_one_process_bitwise(tmp_path, overrides):
    # Each rank reads its window's springs' flags alone, from whichever pieces hold them. The triangles'
    # elements (triangle_springs) gather each edge's state afresh from those flags.
    case = without_defects(HETEROGENEOUS, tmp_path)
    serial = tmp_path / "serial"
    overrides = WINDOW_FRACTURE + overrides
    latdem(["run", case, "-q", "--out", serial, *sets(overrides)])
    for first, then in ((2, 3), (3, None), (None, 2)):
        run = tmp_path / f"from-{first}-on-{then}"
        latdem(["run", case, "-q", "--out", run, "--checkpoint-every", "4000", *sets(overrides)], ranks=first)
        done = latdem(["run", "--resume", run, "-q"], ranks=then)
        # From the last checkpoint: a multiple of 4000 steps (8000 for k1).
        resumed = re.search(r"resumed from step (\d+)", done.stdout)
        assert resumed and int(resumed.group(1)) > 0 and int(resumed.group(1)) % 4000 == 0, done.stdout
        for name in ("history.csv", "breaks.csv", "crack.csv"):
            assert (run / name).read_bytes() == (serial / name).read_bytes(), (first, then, name)
        summary = json.loads((run / "summary.json").read_text())
        assert summary["fracture"] == json.loads((serial / "summary.json").read_text())["fracture"]


def test_windows_take_the_holed_plate_with_a_slit_and_a_weak_zone_bitwise(tmp_path):
    # The slit's springs start broken on every window that holds them, counted once; the crack tracker starts
    # from them (found on the rows the slit spans); the weak zone's springs are weaker on every window.
    case = tmp_path / "defects.toml"
    case.write_text(FRACTURE.read_text() + '\n[[defects]]\nkind = "slit"\nfrom = [0.1, 0.02]\nto = [0.12, 0.07]\n'
                    '\n[[defects]]\nkind = "weak_zone"\nbox = { min = [0.27, 0.0], max = [0.31, 0.1] }\n'
                    'factor = 0.6\n')
    serial = tmp_path / "serial"
    latdem(["run", case, "-q", "--out", serial, *sets(FRACTURE_REDUCED)])
    parallel = tmp_path / "np3"
    done = latdem(["run", case, "--out", parallel, *sets(FRACTURE_REDUCED)], ranks=3)
    assert "each rank holds its window" in memory_line(done.stdout)
    same_results(serial, parallel)
    summary = json.loads((serial / "summary.json").read_text())
    assert any(c["initial"] for c in summary["fracture"]["cracks"]["cracks"])
    history = (serial / "history.csv").read_text().splitlines()
    broken = history[0].split(",").index("broken_springs")
    assert float(history[1].split(",")[broken]) > 5  # the slit's, at t = 0


def test_what_windows_do_not_take_yet_runs_with_the_whole_lattice_and_says_why(tmp_path):
    # Whether the specimen has come apart asks about the whole lattice's intact springs.
    overrides = GRIFFITH_RANDOM + ["stop.crack_spans=true", "time.end_time=5e-4"]
    done = latdem(["check", GRIFFITH, *sets(overrides)])
    assert "each rank holds the whole lattice" in done.stdout, done.stdout
    assert "windows do not take stop.crack_spans yet" in done.stdout, done.stdout
    done = latdem(["run", GRIFFITH, "--out", tmp_path / "np2", *sets(overrides)], ranks=2)
    assert "each rank holds the whole lattice" in memory_line(done.stdout)


@pytest.mark.parametrize("case, overrides", [
    (RANDOM, ["solver=fem", "lattice.spacing=3e-3", "time.end_time=2e-4", "output.snapshot_interval=5e-5"]),
    (MESH_BEAM, ["solver=fem", "time.end_time=1.5e-4"]),
], ids=["random", "mesh"])
def test_the_fem_on_an_irregular_lattices_windows_is_bitwise_the_serial_run_and_resumes_on_other_ranks(
        tmp_path, case, overrides):
    # Each rank holds its elements with a particle of its own and their particles, their masses from every element
    # of theirs; the VTU pieces, and a resume from 3 ranks on 2.
    serial, parallel = run_both(tmp_path, case, overrides, 3)
    same_results(serial, parallel)
    done = latdem(["run", case, "--out", tmp_path / "again", *sets(overrides)], ranks=3)
    held, whole = held_of_whole(done.stdout)
    assert held < 0.6 * whole, (held, whole)
    steps = json.loads((serial / "summary.json").read_text())["steps"]
    run = tmp_path / "resumed"
    latdem(["run", case, "-q", "--out", run, "--checkpoint-every", str(steps // 2), *sets(overrides)], ranks=3)
    done = latdem(["run", "--resume", run, "-q"], ranks=2)
    resumed = re.search(r"resumed from step (\d+)", done.stdout)
    assert resumed and int(resumed.group(1)) > 0 and int(resumed.group(1)) % (steps // 2) == 0, done.stdout
    assert (run / "history.csv").read_bytes() == (serial / "history.csv").read_bytes()


def held_of_whole(stdout):
    line = memory_line(stdout)
    assert "each rank holds its window" in line, line
    return tuple(int(w) for w in line.split("at most ")[1].split(" particles")[0].split(" of the "))




@pytest.mark.parametrize("case, overrides, ranks", [
    (RANDOM, ["lattice.spacing=2e-3", "time.end_time=5e-5"], 3),
    (MESH_BEAM, ["time.end_time=5e-4"], 2),
    (ROOT / "cases/plate-with-hole.toml", ["time.end_time=5e-4"], 3),
], ids=["random", "mesh", "random-domain-with-a-hole"])
def test_each_rank_holds_only_its_window_of_an_irregular_lattice_bitwise(tmp_path, case, overrides, ranks):
    # Each rank builds the whole triangulation (the sampling, the Delaunay or the mesh are whole), then the
    # model of its slab and the particles its edges' crossings join, and lets the whole go; the Lanczos dt of
    # the whole from the ranks' windows together. `latdem check --ranks` says what each will hold.
    serial, parallel = run_both(tmp_path, case, overrides, ranks)
    same_results(serial, parallel)
    done = latdem(["run", case, "--out", tmp_path / "again", *sets(overrides)], ranks=ranks)
    held, whole = held_of_whole(done.stdout)
    assert whole == json.loads((serial / "summary.json").read_text())["lattice"]["particles"]
    assert held < (0.7 if ranks == 2 else 0.5) * whole, (held, whole)
    check = latdem(["check", case, "--ranks", str(ranks), *sets(overrides)]).stdout
    assert "each builds the whole triangulation" in check and "then holds only its window" in check, check
    largest = max(int(l.split("holds ")[1].split(" particles")[0]) for l in check.splitlines()
                  if l.lstrip().startswith("rank "))
    assert largest == held, check


@pytest.mark.parametrize("case, overrides, ranks", [
    (GRIFFITH, GRIFFITH_RANDOM, 3),
    (DIRECT_TENSION_SOFTENING, [], 2),
    (ROOT / "cases/brazilian-disc.toml", ["lattice.spacing=3e-3", "fracture.tensile_strength=1e6"], 3),
], ids=["random-slit-brittle", "random-softening-bilinear", "disc-brittle"])
def test_irregular_windows_break_and_soften_bitwise(tmp_path, case, overrides, ranks):
    # Strengths and break energies by the whole's spring ids on each window; the slit's springs start broken
    # where a window holds them; rank 0 keeps the whole triangulation for breaks.csv's ends and midpoints,
    # particles.csv and the crack tracker, which the other ranks do not hold.
    serial, parallel = run_both(tmp_path, case, overrides, ranks)
    same_results(serial, parallel)
    assert (parallel / "particles.csv").read_bytes() == (serial / "particles.csv").read_bytes()
    assert len((serial / "breaks.csv").read_text().splitlines()) > 10


def test_breaking_irregular_windows_resume_on_other_ranks_and_from_one_process_bitwise(tmp_path):
    overrides = GRIFFITH_RANDOM
    serial = tmp_path / "serial"
    latdem(["run", GRIFFITH, "-q", "--out", serial, *sets(overrides)])
    steps = json.loads((serial / "summary.json").read_text())["steps"]
    every = steps // 3
    for first, then in ((3, 2), (2, None), (None, 3)):
        run = tmp_path / f"from-{first}-on-{then}"
        latdem(["run", GRIFFITH, "-q", "--out", run, "--checkpoint-every", str(every), *sets(overrides)], ranks=first)
        done = latdem(["run", "--resume", run, "-q"], ranks=then)
        resumed = re.search(r"resumed from step (\d+)", done.stdout)
        assert resumed and int(resumed.group(1)) > 0 and int(resumed.group(1)) % every == 0, done.stdout
        for name in ("history.csv", "breaks.csv", "crack.csv"):
            assert (run / name).read_bytes() == (serial / name).read_bytes(), (first, then, name)
    assert len((serial / "breaks.csv").read_text().splitlines()) > 10


def test_irregular_windows_find_node_sets_loads_and_probes_as_one_process(tmp_path):
    # Sets found on the whole triangulation and cut to each window: a box, a circle, a segment of the boundary
    # with a traction on it, a probe on the boundary; velocities given to a box across the ranks.
    case = tmp_path / "sets.toml"
    text = RANDOM.read_text().replace("[[walls]]", '[node_sets]\nimpactor = { box = { min = [0.15, 0.02], max = '
                                      '[0.25, 0.08] } }\ncore = { circle = { centre = [0.2, 0.05], radius = 0.01 } '
                                      '}\ntop_right = { segment = { from = [0.2, 0.1], to = [0.4, 0.1] } }\n\n'
                                      '[[walls]]', 1)
    text += ('\n[[probes]]\nname = "C"\nat = [0.2, 0.051]\non = "core"\n\n[[probes]]\nname = "B"\n'
             'at = [0.0, 0.05]\non = "boundary"\n\n[[loads]]\nname = "T"\nnodes = "top_right"\n'
             'traction = [0.0, -3.0e6]\n\n[[initial_velocities]]\nnodes = "impactor"\nvelocity = [0.0, -5.0]\n')
    case.write_text(text)
    overrides = ["lattice.spacing=2e-3", "time.end_time=1e-4"]
    serial, parallel = run_both(tmp_path, case, overrides, 3)
    same_results(serial, parallel)
    assert json.loads((serial / "summary.json").read_text())["energy"]["kinetic"] > 0


def test_springs_breaking_at_t0_on_windows_are_refused_once_writing_nothing(tmp_path):
    # A wall displaced from the start pulls the edge springs past their strength before the first step: each
    # rank found those breaks on its window alone, so there is no one log of them to run on from.
    case = without_defects(HETEROGENEOUS, tmp_path)
    overrides = WINDOW_FRACTURE + ["time.end_time=2.5e-5", "walls[1].ux=1e-4"]
    serial = tmp_path / "serial"
    latdem(["run", case, "-q", "--out", serial, *sets(overrides)])
    assert float((serial / "breaks.csv").read_text().splitlines()[1].split(",")[0]) == 0.0
    run = tmp_path / "np2"
    done = latdem(["run", case, "-q", "--out", run, *sets(overrides)], ranks=2, check=False)
    assert done.returncode == 2
    assert done.stderr.count("springs break at t = 0, before the first step") == 1, done.stderr
    assert not run.exists() or not any(run.iterdir())


def test_windows_take_node_sets_on_the_boundary_bitwise(tmp_path):
    # A window's cut rows are no boundary (its springs' triangles are counted on the rows built around it):
    # a traction on a segment of the top, a probe on the hole's rim and one on the boundary, on 3 ranks.
    case = tmp_path / "boundary-sets.toml"
    text = FRACTURE.read_text().replace("[[walls]]", '[node_sets]\ntop_right = { segment = { from = [0.2, 0.1039], '
                                         'to = [0.4, 0.1039] } }\nrim = { arc = { centre = [0.2, 0.05196152422706632], '
                                         'radius = 0.0167, from_degrees = 0.0, to_degrees = 360.0 } }\n\n[[walls]]', 1)
    text += ('\n[[loads]]\nname = "T"\nnodes = "top_right"\ntraction = [0.0, -3.0e6]\n\n[[probes]]\nname = "R"\n'
             'at = [0.2, 0.03]\non = "rim"\n\n[[probes]]\nname = "B"\nat = [0.0, 0.05]\non = "boundary"\n')
    case.write_text(text)
    serial = tmp_path / "serial"
    latdem(["run", case, "-q", "--out", serial, *sets(FRACTURE_REDUCED)])
    done = latdem(["run", case, "--out", tmp_path / "np3", *sets(FRACTURE_REDUCED)], ranks=3)
    assert "each rank holds its window" in memory_line(done.stdout)
    same_results(serial, tmp_path / "np3")


# The Python module beside the binary (build/python), and a script that runs a case with it to the end.
PYTHON_MODULE_DIR = Path(os.environ.get("LATDEM_PYTHON_DIR", Path(LATDEM).resolve().parents[1] / "python"))
PYTHON_RUN = """
import json, sys
import latdem
case, out, overrides = sys.argv[1], sys.argv[2], json.loads(sys.argv[3])
sim = latdem.load_case(case, overrides).build(out=out)
sim.run()
breaks = [(b.time, b.spring, b.node_i, b.node_j, b.x, b.y, b.force, b.energy) for b in sim.breaks]
with open(f"{out}.rank-{latdem.rank()}.json", "w") as f:
    json.dump({"ranks": latdem.ranks(), "summary": sim.summary(), "breaks": breaks}, f)
"""


def python_over_ranks(ranks, script, *args, cwd=None):
    """mpirun -np RANKS python3 SCRIPT ARGS with the module beside the binary; skipped where it is not built."""
    if not any(PYTHON_MODULE_DIR.glob("latdem*.so")):
        pytest.skip(f"no Python module in {PYTHON_MODULE_DIR}")
    env = {**ENV, "PYTHONPATH": os.pathsep.join([str(PYTHON_MODULE_DIR), os.environ.get("PYTHONPATH", "")])}
    command = ["mpirun", "-np", str(ranks), "/usr/bin/python3", str(script), *map(str, args)]
    done = subprocess.run(command, env=env, capture_output=True, text=True, timeout=600, cwd=cwd)
    assert done.returncode == 0, f"{command} exited {done.returncode}:\n{done.stdout}\n{done.stderr}"
    return done


@pytest.mark.parametrize("case, overrides", [(PLATE, ["time.steps=3000", "output.snapshot_interval=2e-5"]),
                                             (FRACTURE, FRACTURE_REDUCED),
                                             (GRIFFITH, GRIFFITH_RANDOM)], ids=["elastic", "fracture", "random-slit"])
@pytest.mark.parametrize("ranks", [2, 3])
def test_a_case_run_from_python_under_mpirun_is_bitwise_the_serial_run(tmp_path, case, overrides, ranks):
    serial, parallel = tmp_path / "serial", tmp_path / f"python-np{ranks}"
    latdem(["run", case, "-q", "--out", serial, *sets(overrides)])
    script = tmp_path / "run.py"
    script.write_text(PYTHON_RUN)
    python_over_ranks(ranks, script, case, parallel, json.dumps(overrides))
    # Rank 0 wrote the serial run's folder, each rank its own piece of every snapshot.
    same_results(serial, parallel)
    assert len(list((parallel / "vtu").glob("particles_000001_p*.vtu"))) == ranks
    # Every rank returns the summary rank 0 wrote, and the whole run's breaks, as breaks.csv has them.
    drop = ("wall_time_s", "particle_steps_per_second", "memory")
    written = {k: v for k, v in json.loads((parallel / "summary.json").read_text()).items() if k not in drop}
    assert written["ranks"] == ranks
    breaks = serial / "breaks.csv"  # none without fracture
    rows = [[float(x) for x in r.split(",")] for r in breaks.read_text().splitlines()[1:]] if breaks.exists() else []
    for rank in range(ranks):
        got = json.loads(Path(f"{parallel}.rank-{rank}.json").read_text())
        assert got["ranks"] == ranks
        assert {k: v for k, v in got["summary"].items() if k not in drop} == written, rank
        assert [[float(x) for x in b] for b in got["breaks"]] == rows, rank
    if case == FRACTURE:
        assert len(rows) > 500
    if case == GRIFFITH:
        assert len(rows) > 100


def test_what_python_does_not_share_among_ranks_yet_is_refused_on_every_rank(tmp_path):
    script = tmp_path / "refused.py"
    script.write_text(f"""
import latdem
case = latdem.load_case({str(PLATE)!r}, ["time.steps=10"])
sim = case.build()
refused = []
for call in (lambda: sim.save_checkpoint("x.lcp"), lambda: case.build(resume="x.lcp"),
             lambda: case.add_load("top", (0.0, -1.0), lambda t: 1.0) or case.build()):
    try:
        call()
    except ValueError as e:
        refused.append(str(e))
open(f"refused.{{latdem.rank()}}-of-{{latdem.ranks()}}.txt", "w").write("\\n".join(refused))
""")
    python_over_ranks(2, script, cwd=tmp_path)
    for rank in range(2):
        refused = (tmp_path / f"refused.{rank}-of-2.txt").read_text().splitlines()
        assert [r.split(":")[0] for r in refused] == ["save_checkpoint()", "resume", "add_load"], refused
        assert all("not in a run over MPI ranks yet" in r for r in refused), refused
