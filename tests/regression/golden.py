#!/usr/bin/env python3
"""The regression anchor: the bits of every output of the paper's cases, the
benchmark cases and the configurations the MPI tests cover, as a commit made
them, kept in golden.json beside this file.

  golden.py --binary BIN check NAME     run one entry, compare, exit 1 on any difference
  golden.py --binary BIN record [NAME]  (re)write the digests of all entries or of NAME
  golden.py --list                      the entries' names, one a line (CMake registers a test for each)

A refactoring keeps every digest. A change that is meant to move bits (the
exactly rounded global sums of the MPI issue, say) re-records the entries it
moves, and its commit says which columns moved and why: history.csv is kept
column by column, so a change to the energies' last bits leaves the
displacements', reactions' and breaks' digests standing.

What is compared: every file a run writes, byte for byte, except
summary.json, compared field by field less the fields that depend on the
machine (wall time, rate, threads, ranks), resolved-case.toml, less the
result folder's and the checkout's paths, and the checkpoint files, which
no entry writes. Entries with `ranks` run under mpirun and must give the
serial entry's bits (`same_as`), files split into pieces by rank aside.
"""
import argparse
import hashlib
import json
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
MANIFEST = HERE / "golden.json"
# What a summary holds that the machine decides, not the model.
MACHINE_FIELDS = {"wall_time_s", "particle_steps_per_second", "threads", "threads_available", "ranks", "memory"}
MPI_ENV = {"OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1",
           "OMPI_MCA_mpi_yield_when_idle": "1", "OMPI_MCA_rmaps_base_oversubscribe": "1"}


def sha(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def digests(folder: Path) -> dict:
    """Digest of every file of a result folder; history.csv by column, summary.json by field."""
    out = {}
    for path in sorted(p for p in folder.rglob("*") if p.is_file()):
        name = path.relative_to(folder).as_posix()
        if name.startswith("checkpoints/"):
            continue
        if name == "summary.json":
            summary = json.loads(path.read_text())
            for key in sorted(set(summary) - MACHINE_FIELDS):
                out[f"summary.json:{key}"] = sha(json.dumps(summary[key], sort_keys=True).encode())
        elif name == "history.csv":
            rows = [line.split(",") for line in path.read_text().splitlines()]
            for c, column in enumerate(rows[0]):
                out[f"history.csv:{column}"] = sha("\n".join(r[c] for r in rows[1:]).encode())
        elif name == "resolved-case.toml":
            # It names the result folder, which each run picks, and files
            # of the case (a mesh) by the checkout's absolute path.
            text = path.read_bytes().replace(str(folder).encode(), b"OUT").replace(str(ROOT).encode(), b"ROOT")
            out[name] = sha(text)
        else:
            out[name] = sha(path.read_bytes())
    return out


def run(binary: str, entry: dict, folder: Path) -> None:
    command = [binary, "run", entry["case"], "-q", "--out", str(folder)]
    for override in entry.get("set", []):
        command += ["--set", override]
    env = dict(os.environ)
    if "ranks" in entry:
        command = ["mpirun", "-np", str(entry["ranks"])] + command
        env.update(MPI_ENV)
        env["OMP_NUM_THREADS"] = "1"
    command += ["--threads", str(entry.get("threads", 1))]
    done = subprocess.run(command, cwd=ROOT, env=env, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"{' '.join(command)}: exit {done.returncode}\n{done.stdout}\n{done.stderr}")


def comparable(d: dict, ranked: bool) -> dict:
    """A run over ranks writes its snapshots in pieces (*_pN.vtu, .pvtu): those are compared by the MPI tests."""
    if not ranked:
        return d
    return {k: v for k, v in d.items() if not k.startswith("vtu/") and not k.endswith(".pvd")}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--binary", default=str(ROOT / "build/bin/latdem"))
    parser.add_argument("--list", action="store_true")
    parser.add_argument("action", nargs="?", choices=["check", "record"])
    parser.add_argument("name", nargs="?")
    args = parser.parse_args()
    manifest = json.loads(MANIFEST.read_text())
    entries = {e["name"]: e for e in manifest["entries"]}
    if args.list:
        print("\n".join(entries))
        return 0
    if args.action is None or (args.action == "check" and args.name not in entries):
        parser.error("check needs the NAME of an entry (--list)")
    if args.name is not None and args.name not in entries:
        parser.error(f"no entry {args.name!r} (--list)")
    if args.action == "record" and args.name is not None and "same_as" in entries[args.name]:
        parser.error(f"{args.name} is checked against {entries[args.name]['same_as']}: record that one")
    names = [args.name] if args.name else [n for n in entries if "same_as" not in entries[n]]
    if any("ranks" in entries[n] for n in names) and shutil.which("mpirun") is None:
        print("mpirun not found: the entries over ranks are not run here")
        return 0
    failed = False
    for name in names:
        entry = entries[name]
        work = Path(tempfile.mkdtemp(prefix=f"latdem-golden-{name}-"))
        run(args.binary, entry, work / "out")
        got = digests(work / "out")
        if args.action == "record":
            manifest["digests"][name] = got
            shutil.rmtree(work)
            print(f"{name}: {len(got)} digests")
            continue
        expected = manifest["digests"][entry.get("same_as", name)]
        ranked = "ranks" in entry
        want, have = comparable(expected, ranked), comparable(got, ranked)
        changed = sorted(k for k in want.keys() & have.keys() if want[k] != have[k])
        missing, extra = sorted(want.keys() - have.keys()), sorted(have.keys() - want.keys())
        if changed or missing or extra:
            failed = True
            print(f"{name}: differs from the recorded bits (outputs kept in {work / 'out'})")
            for label, keys in (("changed", changed), ("no longer written", missing), ("new", extra)):
                if keys:
                    print(f"  {label}: {', '.join(keys)}")
        else:
            print(f"{name}: {len(want)} digests equal")
            shutil.rmtree(work)
    if args.action == "record":
        MANIFEST.write_text(json.dumps(manifest, indent=1, sort_keys=False) + "\n")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
