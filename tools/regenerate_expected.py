#!/usr/bin/env python3
"""Regenerates cases/<case>.expected.json: runs latdem on a case with each
listed variant (--set overrides) and keeps the numbers a regression test
compares against (counts, time step, probe and wall results).

Usage: tools/regenerate_expected.py BUILD_DIR CASE.toml [--variant NAME KEY=VALUE ...]...
Run it only after a change that is meant to alter results, and say why in the commit.
"""
import json
import subprocess
import sys
import tempfile
from pathlib import Path

KEPT = ("lattice", "dt", "dt_bound", "steps", "probes", "walls", "energy")


def run(binary, case, overrides, out):
    args = [binary, "run", case, "--out", out, "-q"]
    for o in overrides:
        args += ["--set", o]
    subprocess.run(args, check=True, stdout=subprocess.DEVNULL)
    summary = json.loads((Path(out) / "summary.json").read_text())
    return {k: summary[k] for k in KEPT if k in summary}


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    build, case = sys.argv[1], sys.argv[2]
    binary = str(Path(build) / "bin" / "latdem")
    variants, current = {}, None
    for arg in sys.argv[3:]:
        if arg == "--variant":
            current = None
        elif current is None:
            current = arg
            variants[current] = []
        else:
            variants[current].append(arg)
    if not variants:
        variants = {"default": []}
    expected = {"case": case, "tolerance_relative": 1e-6, "variants": {}}
    with tempfile.TemporaryDirectory() as tmp:
        for name, overrides in variants.items():
            result = run(binary, case, overrides, str(Path(tmp) / name))
            expected["variants"][name] = {"set": overrides, "expected": result}
    target = Path(case).with_suffix(".expected.json")
    target.write_text(json.dumps(expected, indent=2) + "\n")
    print(f"wrote {target}")


if __name__ == "__main__":
    main()
