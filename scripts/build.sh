#!/usr/bin/env bash
# Installs the dependencies (Debian packages) and builds latdem in build/ (Release).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
# The Python module for Debian's python3 (which has numpy and pytest), not
# whichever python3 comes first on PATH.
python=()
[ -x /usr/bin/python3 ] && python=(-DPython3_EXECUTABLE=/usr/bin/python3)
# With MPI (mpirun -np N latdem run, docs/parallel.md): Debian's Open MPI.
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DLATDEM_MPI=ON "${python[@]}" >/dev/null
cmake --build build -j"$(nproc)" "$@"
