#!/usr/bin/env bash
# The paper's Section 5: both fracture cases at the paper's strength
# (sigma_0 = 250 MPa) and at a quarter of it (62.5 MPa, where the plate does
# break), two runs at a time, then Fig. 8 and the crack pictures at 1.70,
# 2.00 and 2.30 ms in results/fracture-figures/, and a table of the four runs
# (tools/summarize_runs.py, from their summary.json and resolved-case.toml).
# Measured with `time` on a 2-core VM: 2 min 28 s for the runs and the
# figures, the build already up to date (4-5 min while the VM was also compiling).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh --target latdem_cli
run() { build/bin/latdem run "$@" -q; }
# Waits for every background run and fails if any did (a bare `wait` would not).
wait_all() { local s=0 p; for p in $(jobs -p); do wait "$p" || s=$?; done; return "$s"; }
hom=results/plate-fracture-homogeneous
het=results/plate-fracture-heterogeneous
run cases/plate-fracture-homogeneous.toml --out "$hom" &
run cases/plate-fracture-heterogeneous.toml --out "$het" &
wait_all
run cases/plate-fracture-homogeneous.toml --set fracture.strength=62.5e6 --out "$hom-62.5MPa" &
run cases/plate-fracture-heterogeneous.toml --set fracture.strength=62.5e6 --set fracture.standard_deviation=6.25e6 \
  --out "$het-62.5MPa" &
wait_all
# Legends and titles name each run by its case kind and strength, read from its resolved-case.toml.
/usr/bin/python3 tools/plot_fracture.py results/fracture-figures "$hom-62.5MPa" "$het-62.5MPa" "$hom"
echo
/usr/bin/python3 tools/summarize_runs.py "$hom" "$het" "$hom-62.5MPa" "$het-62.5MPa"
