#!/usr/bin/env bash
# The paper's Section 4 plate, with small and finite kinematics: results in
# results/plate-elastic{,-finite}/ and a plot of u_E, q_E and the wall
# reactions in results/plate-elastic.png; then the DEM-against-FEM study of
# Figs. 4-7 over Poisson's ratio, in results/plate-study/ (docs/validation.md);
# last, a table of the two plate runs (tools/summarize_runs.py, from their
# summary.json and resolved-case.toml).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh --target latdem_cli
build/bin/latdem run cases/plate-elastic.toml
build/bin/latdem run cases/plate-elastic.toml --set springs.kinematics=finite --out results/plate-elastic-finite
# Legend and title name each run by its model and kinematics, read from its resolved-case.toml.
/usr/bin/python3 tools/plot_history.py results/plate-elastic.png results/plate-elastic results/plate-elastic-finite
build/bin/latdem study cases/plate-study.toml
echo
/usr/bin/python3 tools/summarize_runs.py results/plate-elastic results/plate-elastic-finite
echo "DEM against FEM over Poisson's ratio: results/plate-study/table.md, figures in results/plate-study/figures/"
