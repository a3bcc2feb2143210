"""The docs against the program: docs/case-files.md's lists of the files a run
and a study write, of the columns of history.csv and the CSV records, of the
VTU snapshots' data and of summary.json's fields, and README.md's commands.

Everything listed comes from the docs and from what small runs write, never
from a list kept here: a file, column or field the program starts writing
fails here until the docs name it, and one the docs name that no run writes
fails too. Only the words of the docs' "Written by" legend (which runs write
a file) are read here, and the legend is checked to be those words.

Run by ctest (docs.pytest) with LATDEM_BINARY set to bin/latdem, or
LATDEM_BINARY=build/bin/latdem python3 -m pytest tests/docs -q."""
import csv
import importlib.util
import json
import os
import re
import shutil
import subprocess
import tomllib
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
CASE_FILES = ROOT / "docs/case-files.md"
README = ROOT / "README.md"
LATDEM = os.environ.get("LATDEM_BINARY", str(ROOT / "build/bin/latdem"))
PLATE = ROOT / "cases/plate-elastic.toml"
FRACTURE = ROOT / "cases/plate-fracture-homogeneous.toml"
# The Section 4 plate on 123 particles, 400 steps (0.1 s).
SMALL = ["lattice.subdivisions=20", "time.steps=400", "time.dt=auto"]
# The fracture plate on 1126 particles with a larger hole, which breaks in 1 s (tests/python/conftest.py).
FRACTURE_REDUCED = ["lattice.subdivisions=60", "lattice.rows=19", "defects[0].radius=0.0167",
                    "defects[0].centre=[0.2, 0.05196152422706632]", "fracture.strength=40e6",
                    "time.end_time=2.5e-3", "time.safety=0.1"]
# A wall flung at 1e5 m/s toward 100 m leaves any plate: exit 3 (tests/cli/test_checkpoints.cpp).
BLOW_UP = ["lattice.subdivisions=24", "time.steps=20000", "walls[1].ux={ velocity = 1.0e5, end_displacement = 100.0 }"]
MPI_ENV = {**os.environ, "OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1",
           "OMPI_MCA_mpi_yield_when_idle": "1", "OMPI_MCA_rmaps_base_oversubscribe": "1", "OMP_NUM_THREADS": "1"}


# --- What runs write ------------------------------------------------------------------------------

@dataclass(frozen=True)
class Kind:
    """One kind of run, by what docs/case-files.md's "Written by" tells apart."""
    name: str
    case: Path
    overrides: tuple = ()
    options: tuple = ()
    snapshots: bool = True
    fem: bool = False
    breaking: bool = False
    checkpointed: bool = False
    blow_up: bool = False
    ranks: int = 1
    sequentially_linear: bool = False


def mpi_build():
    """mpirun is here and the binary is built with MPI (one without would run N serial copies)."""
    if shutil.which("mpirun") is None or shutil.which("ldd") is None:
        return False
    linked = subprocess.run(["ldd", LATDEM], capture_output=True, text=True).stdout
    return "libmpi" in linked


KINDS = [
    Kind("elastic", PLATE, tuple(SMALL)),
    Kind("fem", PLATE, (*SMALL, "solver=fem"), fem=True),
    Kind("no-snapshots", PLATE, (*SMALL, "output.vtu=false"), snapshots=False),
    Kind("breaking", FRACTURE, tuple(FRACTURE_REDUCED), breaking=True),
    Kind("checkpointed", PLATE, tuple(SMALL), ("--checkpoint-every", "100"), checkpointed=True),
    Kind("blow-up", PLATE, tuple(BLOW_UP), blow_up=True),
    Kind("sequentially-linear", ROOT / "cases/notched-beam-3pb-fracture.toml",
         ("solver=static", "time.damping=0", "stop.breaks=5"), breaking=True, sequentially_linear=True),
]
if mpi_build():
    KINDS.append(Kind("mpi", PLATE, tuple(SMALL), ("--checkpoint-every", "100"), checkpointed=True, ranks=2))


def run_latdem(kind, out):
    command = ([] if kind.ranks == 1 else ["mpirun", "-np", str(kind.ranks)]) + [
        LATDEM, "run", str(kind.case), "-q", "--threads", "1", "--out", str(out), *kind.options,
        *[a for o in kind.overrides for a in ("--set", o)]]
    done = subprocess.run(command, cwd=ROOT, env=MPI_ENV, capture_output=True, text=True, timeout=300)
    assert done.returncode == (3 if kind.blow_up else 0), f"{command}: exit {done.returncode}\n{done.stderr}"
    return Path(out)


def written(folder):
    """Every file under FOLDER, relative, and any empty folder (with a trailing /)."""
    folder = Path(folder)
    files = set()
    for path in folder.rglob("*"):
        if path.is_file():
            files.add(path.relative_to(folder).as_posix())
        elif path.is_dir() and not any(path.iterdir()):
            files.add(path.relative_to(folder).as_posix() + "/")
    return files


@pytest.fixture(scope="session")
def runs(tmp_path_factory):
    """One run of each kind: {kind name: (Kind, folder)}."""
    base = tmp_path_factory.mktemp("runs")
    return {k.name: (k, run_latdem(k, base / k.name)) for k in KINDS}


# --- Reading docs/case-files.md -------------------------------------------------------------------

def lines_of(path):
    """(line number, line) outside code blocks."""
    out, in_code = [], False
    for number, line in enumerate(path.read_text().splitlines(), 1):
        if line.startswith("```"):
            in_code = not in_code
        elif not in_code:
            out.append((number, line))
    return out


def section(path, heading):
    """The lines under a heading (## or ###) up to the next heading of its level or above."""
    lines = lines_of(path)
    level = heading.split(" ")[0]
    starts = [k for k, (_, line) in enumerate(lines) if line == heading]
    assert len(starts) == 1, f"{path.name}: one heading '{heading}', found {len(starts)}"
    body = []
    for number, line in lines[starts[0] + 1:]:
        m = re.match(r"(#+) ", line)
        if m and len(m.group(1)) <= len(level):
            break
        body.append((number, line))
    return body


def cells_of(line):
    """A table row's cells; \\| is a | inside a cell."""
    return [c.strip().replace("\\|", "|") for c in re.split(r"(?<!\\)\|", line.strip()[1:-1])]


def table(path, heading, header):
    """The rows (line number, cells) of the table with that header under the heading."""
    rows, found, inside = [], False, False
    for number, line in section(path, heading):
        if not line.startswith("|"):
            inside = False
            continue
        cells = cells_of(line)
        if cells == header:
            assert not found, f"{path.name}:{number}: a second table {header} under '{heading}'"
            found = inside = True
        elif inside and not set(line) <= set("|-: "):
            assert len(cells) == len(header), f"{path.name}:{number}: {len(header)} cells, got {len(cells)}"
            rows.append((number, cells))
    assert found, f"{path.name}: no table {header} under '{heading}'"
    return rows


def code_names(text):
    return re.findall(r"`([^`]+)`", text)


def paragraph_after(path, heading):
    """The text of the section's first paragraph."""
    text = []
    for _, line in section(path, heading):
        if not line.strip():
            if text:
                break
            continue
        text.append(line.strip())
    return " ".join(text)


# "Written by": the words of the legend, each what a run kind is.
RUN_WORDS = {
    "every run": lambda k: True,
    "every run but a blow-up": lambda k: not k.blow_up,
    "runs with snapshots": lambda k: k.snapshots,
    "not the FEM": lambda k: not k.fem,
    "on one process": lambda k: k.ranks == 1,
    "over MPI ranks": lambda k: k.ranks > 1,
    "breaking runs": lambda k: k.breaking,
    "checkpointed runs": lambda k: k.checkpointed,
    "a blow-up": lambda k: k.blow_up,
    "sequentially linear analyses": lambda k: k.sequentially_linear,
}
STUDY_WORDS = {
    "every study": lambda plots: True,
    "studies with plots": lambda plots: plots,
}


def written_by(cell, words, where):
    """The test a 'Written by' cell makes: all the words it names, joined by commas."""
    parts = [p.strip() for p in cell.split(",")]
    unknown = [p for p in parts if p not in words]
    assert not unknown, f"{where}: 'Written by' {unknown} is none of the legend's words {sorted(words)}"
    return lambda k: all(words[p](k) for p in parts)


def file_pattern(name):
    """A documented file name as a regex: NNNNNN that many digits, <...> any name, * anything; a
    folder (trailing /) holds anything."""
    out = ""
    for token in re.split(r"(<[^>]+>|N{5,}|\*)", name):
        if token.startswith("<"):
            out += "[^/]+"
        elif re.fullmatch(r"N{5,}", token):
            out += r"\d{%d}" % len(token)
        elif token == "*":
            out += "[^/]*"
        else:
            out += re.escape(token)
    return re.compile(out + (".+" if name.endswith("/") else "") + r"\Z")


@dataclass
class FileRow:
    line: int
    names: list
    writes: object  # Kind -> bool
    content: str

    def matches(self, file):
        return any(file_pattern(n).match(file) for n in self.names)


def file_rows(heading, words):
    rows = []
    for line, (names, by, content) in table(CASE_FILES, heading, ["File", "Written by", "Content"]):
        where = f"docs/case-files.md:{line}"
        assert code_names(names), f"{where}: a file row names its files in backticks"
        rows.append(FileRow(line, code_names(names), written_by(by, words, where), content))
    return rows


def run_file_rows():
    return file_rows("## Files a run writes", RUN_WORDS)


def expected_and_undocumented(rows, kind, files):
    """What the rows say KIND writes and did not, and what it wrote that no row names."""
    failures = []
    for row in rows:
        for name in row.names:
            found = sorted(f for f in files if file_pattern(name).match(f))
            if row.writes(kind) and not found:
                failures.append(f"docs/case-files.md:{row.line}: {name} is not written by the {kind.name} run")
            if not row.writes(kind) and found:
                failures.append(f"docs/case-files.md:{row.line}: {name} is written by the {kind.name} run "
                                f"({found[0]}), which 'Written by' leaves out")
    for f in sorted(files):
        if not any(row.matches(f) for row in rows):
            failures.append(f"the {kind.name} run writes {f}, which docs/case-files.md does not list")
    return failures


# --- The files --------------------------------------------------------------------------------------

def test_the_legend_names_the_words_of_written_by():
    legend = paragraph_after(CASE_FILES, "## Files a run writes")
    assert set(re.findall(r"\*\*([^*]+)\*\*", legend)) == set(RUN_WORDS), legend


@pytest.mark.parametrize("name", [k.name for k in KINDS])
def test_a_run_writes_the_documented_files_and_no_others(runs, name):
    kind, folder = runs[name]
    failures = expected_and_undocumented(run_file_rows(), kind, written(folder))
    assert not failures, "\n".join(failures)


def test_mpi_runs_are_checked_where_mpi_is_built():
    if not mpi_build():
        pytest.skip("no MPI build here: the rows 'over MPI ranks' are only checked absent from serial runs")


def test_a_rerun_replaces_every_documented_file_and_keeps_the_users(runs, tmp_path):
    """The output folder: a run into an earlier run's folder deletes what the docs list, nothing else."""
    folder = tmp_path / "again"
    shutil.copytree(runs["breaking"][1], folder)
    shutil.copytree(runs["checkpointed"][1] / "checkpoints", folder / "checkpoints")
    shutil.copy(runs["blow-up"][1] / "blowup.json", folder)
    (folder / "notes.txt").write_text("mine\n")
    (folder / "mine").mkdir()
    (folder / "mine/plot.py").write_text("mine\n")
    kind, elastic = runs["elastic"]
    run_latdem(kind, folder)
    assert written(folder) == written(elastic) | {"notes.txt", "mine/plot.py"}


def columns_of(content):
    """A file row's "Columns `a`, `b`, ...", or None."""
    m = re.search(r"Columns ((?:`[^`]+`(?:, |,? and )?)+)", content)
    return code_names(m.group(1)) if m else None


@pytest.mark.parametrize("name", [k.name for k in KINDS])
def test_csv_records_have_the_documented_columns(runs, name):
    kind, folder = runs[name]
    checked = 0
    for row in run_file_rows():
        columns = columns_of(row.content)
        if columns is None or not row.writes(kind):
            continue
        for f in sorted(f for f in written(folder) if row.matches(f)):
            with open(folder / f, newline="") as file:
                assert next(csv.reader(file)) == columns, f"docs/case-files.md:{row.line}: {f} of the {name} run"
            checked += 1
    if kind.breaking:
        assert checked >= 3, "breaks.csv, particles.csv and crack.csv name their columns"


def documented_arrays(content):
    """A VTU row's point and cell data: {"PointData": {name: breaking-only}, "CellData": {...}}."""
    arrays = {"PointData": {}, "CellData": {}}
    for m in re.finditer(r"\b(point|cell) data ", content):
        kind = "PointData" if m.group(1) == "point" else "CellData"
        i = m.end()
        while (name := re.compile(r"\s*(?:,\s*(?:and\s+)?|and\s+)?`([A-Za-z_][A-Za-z0-9_]*)`").match(content, i)):
            i = name.end()
            remark = ""
            if (paren := re.compile(r"\s*\(").match(content, i)):
                j, depth = paren.end(), 1
                while depth:
                    depth += {"(": 1, ")": -1}.get(content[j], 0)
                    j += 1
                remark, i = content[paren.end():j - 1], j
            arrays[kind][name.group(1)] = remark.startswith("breaking runs only")
    return arrays


def vtu_arrays(path):
    """The names of a .vtu file's point and cell data (its XML head, before the appended bytes)."""
    head = path.read_bytes().split(b"<AppendedData")[0].decode()
    arrays = {"PointData": set(), "CellData": set()}
    for kind, body in re.findall(r"<(PointData|CellData)[^>]*>(.*?)</\1>", head, re.S):
        arrays[kind] |= set(re.findall(r'Name="([^"]+)"', body))
    return arrays


@pytest.mark.parametrize("name", [k.name for k in KINDS if k.snapshots and k.ranks == 1])
def test_snapshots_hold_the_documented_data(runs, name):
    kind, folder = runs[name]
    failures, checked = [], 0
    for row in run_file_rows():
        doc = documented_arrays(row.content)
        if not (doc["PointData"] or doc["CellData"]) or not row.writes(kind):
            continue
        last = sorted(f for f in written(folder) if row.matches(f))[-1]
        have = vtu_arrays(folder / last)
        checked += 1
        for data in ("PointData", "CellData"):
            for array in sorted(have[data] - set(doc[data])):
                failures.append(f"docs/case-files.md:{row.line}: {last} has {data} '{array}', not documented")
            for array, breaking_only in doc[data].items():
                if (array in have[data]) != (kind.breaking or not breaking_only):
                    failures.append(f"docs/case-files.md:{row.line}: {data} '{array}' in {last} of the {name} run: "
                                    f"{'missing' if array not in have[data] else 'there, though breaking runs only'}")
    assert checked, "no VTU row names its data"
    assert not failures, "\n".join(failures)


# --- history.csv ----------------------------------------------------------------------------------

def probes_and_walls(folder):
    case = tomllib.loads((folder / "resolved-case.toml").read_text())
    return [p["name"] for p in case.get("probes", [])], [w["name"] for w in case.get("walls", [])]


@pytest.mark.parametrize("name", [k.name for k in KINDS])
def test_history_has_the_documented_columns_in_their_order(runs, name):
    kind, folder = runs[name]
    probes, walls = probes_and_walls(folder)
    expected = []
    for line, (column, _, meaning) in table(CASE_FILES, "### history.csv", ["Column", "Unit", "Meaning"]):
        if meaning.startswith("Breaking runs only") and not kind.breaking:
            continue
        names = code_names(column)
        if any("<probe>" in n for n in names):
            expected += [n.replace("<probe>", p) for p in probes for n in names]
        elif any("<wall>" in n for n in names):
            expected += [n.replace("<wall>", w) for w in walls for n in names]
        else:
            expected += names
    with open(folder / "history.csv", newline="") as f:
        header = next(csv.reader(f))
    assert header == expected, f"history.csv of the {name} run against docs/case-files.md's column table"


# --- summary.json ---------------------------------------------------------------------------------

class SummaryDoc:
    """docs/case-files.md's summary.json table: each field's path (a.b, <name>, []) and when it is
    there, and each object row's fields named in its Meaning."""

    FIELD = re.compile(r"`([A-Za-z_][A-Za-z0-9_]*)`(?:\s*`\{([^}]*)\}`)?")

    def __init__(self):
        self.when = {}       # path -> "always" | "breaking" | "optional"
        self.line = {}
        self.in_meaning = {}  # path -> {field: "always"}, read when the value is an object
        for line, (keys, meaning) in table(CASE_FILES, "### summary.json", ["Key", "Meaning"]):
            when = ("breaking" if meaning.startswith("Breaking runs only")
                    else "optional" if meaning.startswith("Present only when") else "always")
            for key in code_names(keys):
                parts = key.split(".")
                for k in range(1, len(parts)):
                    self.declare(".".join(parts[:k]), "always", line)
                self.declare(key, when, line, meaning)

    def declare(self, key, when, line, meaning=None):
        if key.endswith("[]"):
            self.declare(key[:-2], when, line)
        if meaning is not None or key not in self.when:
            self.when[key], self.line[key] = when, line
        if meaning is not None:
            fields = self.in_meaning.setdefault(key, {})
            for name, inner in self.FIELD.findall(meaning):
                fields[name] = "always"
                if inner:
                    self.in_meaning.setdefault(f"{key}.{name}", {}).update(
                        {x.strip(): "always" for x in inner.split(",")})

    def fields_of(self, path):
        fields = dict(self.in_meaning.get(path, {}))
        prefix = f"{path}." if path else ""
        for key, when in self.when.items():
            rest = key[len(prefix):]
            if key.startswith(prefix) and rest and "." not in rest and not rest.endswith("[]"):
                fields[rest] = when
        return fields

    def named(self, path):
        return any(key.startswith(f"{path}.<name>") for key in self.when)


def summary_failures(doc, value, path, kind, failures):
    where = path or "the top level"
    if isinstance(value, dict):
        if doc.named(path):
            for v in value.values():
                summary_failures(doc, v, f"{path}.<name>", kind, failures)
            return
        fields = doc.fields_of(path)
        for field in sorted(set(value) - set(fields)):
            failures.append(f"summary.json of the {kind.name} run: '{field}' in {where} is not documented")
        for field, when in sorted(fields.items()):
            there = field in value
            if when == "always" and not there:
                failures.append(f"summary.json of the {kind.name} run: {where} lacks the documented '{field}'")
            if when == "breaking" and there != kind.breaking:
                failures.append(f"summary.json of the {kind.name} run: '{field}' in {where} is "
                                f"{'there' if there else 'missing'}, documented as breaking runs only")
        for field, v in value.items():
            summary_failures(doc, v, f"{path}.{field}" if path else field, kind, failures)
    elif isinstance(value, list) and any(isinstance(v, dict) for v in value):
        if f"{path}[]" not in doc.in_meaning:
            failures.append(f"summary.json of the {kind.name} run: the objects of the list {path} are not documented "
                            f"(a row `{path}[]`)")
            return
        for v in value:
            summary_failures(doc, v, f"{path}[]", kind, failures)


@pytest.mark.parametrize("name", [k.name for k in KINDS if not k.blow_up])
def test_summary_has_the_documented_fields_and_no_others(runs, name):
    kind, folder = runs[name]
    failures = []
    summary_failures(SummaryDoc(), json.loads((folder / "summary.json").read_text()), "", kind, failures)
    assert not failures, "\n".join(failures)


def test_every_documented_summary_field_is_written_by_some_run(runs):
    doc, seen = SummaryDoc(), set()

    def walk(value, path):
        seen.add(path)
        if isinstance(value, dict):
            for k, v in value.items():
                p = f"{path}.<name>" if doc.named(path) else (f"{path}.{k}" if path else k)
                walk(v, p)
        elif isinstance(value, list):
            for v in value:
                walk(v, f"{path}[]")

    for kind, folder in runs.values():
        if not kind.blow_up:
            walk(json.loads((folder / "summary.json").read_text()), "")
    never = [f"docs/case-files.md:{doc.line[p]}: {p}" for p, when in doc.when.items()
             if when != "optional" and p not in seen]
    assert not never, "documented, written by no run:\n" + "\n".join(never)


# --- Studies --------------------------------------------------------------------------------------

def can_plot():
    python = "/usr/bin/python3" if Path("/usr/bin/python3").exists() else "python3"
    return subprocess.run([python, "-c", "import matplotlib"], capture_output=True).returncode == 0


def test_a_study_writes_the_documented_files(tmp_path):
    plots = can_plot()
    study = tmp_path / "study.toml"
    study.write_text(f'case = "{PLATE}"\npoisson_ratios = [0.25, 0.4]\nmodels = ["normal_shear", "fem"]\n'
                     f'set = {json.dumps(SMALL)}\n')
    out = tmp_path / "out"
    done = subprocess.run([LATDEM, "study", str(study), "--out", str(out), "-j", "2",
                           *([] if plots else ["--no-plots"])], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stdout + done.stderr
    files = written(out)
    rows = file_rows("## Study files (`latdem study`)", STUDY_WORDS)
    failures = []
    for row in rows:
        for name in row.names:
            found = [f for f in files if file_pattern(name).match(f)]
            if row.writes(plots) != bool(found):
                failures.append(f"docs/case-files.md:{row.line}: {name} {'not ' if not found else ''}written "
                                f"by a study {'with' if plots else 'without'} plots")
    failures += [f"the study writes {f}, which docs/case-files.md does not list"
                 for f in sorted(files) if not any(r.matches(f) for r in rows)]
    # Each pair's run folder, but for the pair its model refuses (normal_shear at 0.4).
    index = json.loads((out / "runs.json").read_text())
    assert sum(r["refused"] is not None for r in index) == 1, index
    for r in index:
        assert (out / r["dir"]).is_dir() == (r["refused"] is None), r
        if r["refused"] is None:
            kind = Kind(r["dir"], PLATE, snapshots=False, fem=r["model"] == "fem")
            failures += expected_and_undocumented(run_file_rows(), kind, written(out / r["dir"]))
    assert not failures, "\n".join(failures)
    # table.csv's columns, as the paragraph under the keys gives them (fem is among the models).
    text = " ".join(line for _, line in section(CASE_FILES, "## Study files (`latdem study`)"))
    m = re.search(r"`table\.csv` columns: (.*?), then (.*?), each followed by `([^`]+)`.*?then `([^`]+)` and `([^`]+)`",
                  text)
    assert m, "docs/case-files.md gives table.csv's columns"
    columns = code_names(m.group(1)) + [c + s for c in code_names(m.group(2)) for s in ("", m.group(3))]
    with open(out / "table.csv", newline="") as f:
        assert next(csv.reader(f)) == columns + [m.group(4), m.group(5)]


# --- README.md and the command lines ----------------------------------------------------------------

def help_of(*command):
    done = subprocess.run([LATDEM, *command, "--help"], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return done.stdout


def subcommands(help_text):
    return re.findall(r"^  ([a-z][a-z-]*)  ", help_text.split("Subcommands:")[1], re.M) \
        if "Subcommands:" in help_text else []


def options(help_text):
    return set(re.findall(r"(?<![\w-])(--?[A-Za-z][\w-]*)", help_text.split("Options:")[1]))


def code_block_after(path, heading, prefix):
    """The lines of the first code block under a heading that start with PREFIX."""
    lines = path.read_text().splitlines()
    start = lines.index(heading)
    block, inside = [], False
    for line in lines[start + 1:]:
        if line.startswith("```"):
            if inside:
                break
            inside = True
        elif inside and line.startswith(prefix):
            block.append(line)
    return block


def command_failures(lines, prefix, where):
    """Each listed command and its options against --help; every command of --help listed."""
    failures, listed = [], set()
    top = subcommands(help_of())
    for line in lines:
        words = line[len(prefix):].split("#")[0].split()
        command = [words[0]]
        if command[0] not in top:
            failures.append(f"{where}: '{command[0]}' is not a command of latdem --help ({top})")
            continue
        inner = subcommands(help_of(command[0]))
        if inner:
            if len(words) < 2 or words[1] not in inner:
                failures.append(f"{where}: '{line}' names none of latdem {command[0]}'s commands {inner}")
                continue
            command.append(words[1])
        listed.add(command[0])
        known = options(help_of(*command))
        for option in re.findall(r"(?<![\w-])(--?[A-Za-z][\w-]*)", " ".join(words)):
            if option not in known:
                failures.append(f"{where}: '{option}' is not an option of latdem {' '.join(command)}")
    failures += [f"{where} does not list latdem {c}" for c in top if c not in listed]
    return failures


def test_the_readme_lists_latdems_commands_as_help_gives_them():
    lines = code_block_after(README, "## Using latdem", "build/bin/latdem ")
    assert lines, "README.md: a code block of build/bin/latdem commands under '## Using latdem'"
    failures = command_failures(lines, "build/bin/latdem ", "README.md, Using latdem")
    assert not failures, "\n".join(failures)


def test_case_files_md_lists_latdems_commands_as_help_gives_them():
    lines = code_block_after(CASE_FILES, "# Case files", "latdem ")
    failures = command_failures(lines, "latdem ", "docs/case-files.md's command lines")
    assert not failures, "\n".join(failures)


def test_the_readme_says_what_latdem_is_then_gives_the_two_commands():
    """The project's rule: the README opens with the two commands that set everything up, under one
    sentence saying what latdem is."""
    lines = README.read_text().splitlines()
    assert lines[0] == "# latdem"
    fence = next(k for k, line in enumerate(lines) if line.startswith("```"))
    sentence = " ".join(line.strip() for line in lines[1:fence] if line.strip())
    assert re.fullmatch(r"latdem [^.]*(\.[^ .][^.]*)*\.", sentence), f"one sentence, got: {sentence!r}"
    close = next(k for k in range(fence + 1, len(lines)) if lines[k].startswith("```"))
    commands = [line.split("#")[0].strip() for line in lines[fence + 1:close] if line.strip()]
    assert commands == ["scripts/run-plate.sh", "scripts/test.sh"]
