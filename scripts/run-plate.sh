#!/usr/bin/env bash
# The paper's Section 4 plate, with small and finite kinematics: results in
# results/plate-elastic{,-finite}/ and a plot of u_E, q_E and the wall
# reactions in results/plate-elastic.png; then the DEM-against-FEM study of
# Figs. 4-7 over Poisson's ratio, in results/plate-study/ (docs/validation.md).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh --target latdem_cli
build/bin/latdem run cases/plate-elastic.toml
build/bin/latdem run cases/plate-elastic.toml --set springs.kinematics=finite --out results/plate-elastic-finite
/usr/bin/python3 tools/plot_history.py results/plate-elastic.png \
  results/plate-elastic=small results/plate-elastic-finite=finite
build/bin/latdem study cases/plate-study.toml
