#!/usr/bin/env bash
# The paper's Section 5: both fracture cases at the paper's strength
# (sigma_0 = 250 MPa) and at a quarter of it (62.5 MPa, where the plate does
# break), two runs at a time, then Fig. 8 and the crack pictures at 1.70,
# 2.00 and 2.30 ms in results/fracture-figures/. About 8 minutes on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh --target latdem_cli
run() { build/bin/latdem run "$@" -q; }
run cases/plate-fracture-homogeneous.toml &
run cases/plate-fracture-heterogeneous.toml &
wait
run cases/plate-fracture-homogeneous.toml --set fracture.strength=62.5e6 \
  --out results/plate-fracture-homogeneous-62.5MPa &
run cases/plate-fracture-heterogeneous.toml --set fracture.strength=62.5e6 --set fracture.standard_deviation=6.25e6 \
  --out results/plate-fracture-heterogeneous-62.5MPa &
wait
/usr/bin/python3 tools/plot_fracture.py results/fracture-figures \
  results/plate-fracture-homogeneous-62.5MPa=homogeneous results/plate-fracture-heterogeneous-62.5MPa=heterogeneous \
  "results/plate-fracture-homogeneous=homogeneous, 250 MPa"
for d in results/plate-fracture-*; do
  /usr/bin/python3 -c "import json,sys; f=json.load(open(sys.argv[1]+'/summary.json'))['fracture']; print(sys.argv[1], f['broken_springs'], 'broken; first break', f['first_break'])" "$d"
done
