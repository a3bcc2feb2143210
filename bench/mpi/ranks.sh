#!/usr/bin/env bash
# One step's cost over MPI ranks against threads in one process
# (docs/parallel.md): the Section 4 plate refined to about 1e6 and 4e6
# particles, STEPS steps (no VTU; history rows at the first and last step), run as one process on 1 and 2 OpenMP
# threads and with mpirun -np 1 and 2 (one thread a rank); each run's
# summary.json wall_time_s (the step loop), in one table, and the history of
# every run compared with the serial one's, byte for byte. On stderr, for
# each MPI run, how long a rank waited for its halos and in the completion.
#   bench/mpi/ranks.sh [STEPS] [SUBDIVISIONS ...]     (default: 200 steps; 1860 and 3720 subdivisions)
set -euo pipefail
cd "$(dirname "$0")/../.."
steps=${1:-200}
shift || true
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(1860 3720)
latdem=${LATDEM:-build/bin/latdem}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
seconds() { /usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['wall_time_s'])" "$1/summary.json"; }
echo "machine: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores; load $(cut -d' ' -f1-3 /proc/loadavg)"
printf "| particles | how | step loop (s) | ns per particle-step | history equal to 1 thread |\n|---|---|---|---|---|\n"
for n in "${sizes[@]}"; do
  case_args=(run cases/plate-elastic.toml --set "lattice.subdivisions=$n" --set "time.steps=$steps"
             --set output.vtu=false --set output.history_interval=1.0 --set time.dt=auto)
  particles=$("$latdem" check cases/plate-elastic.toml --set "lattice.subdivisions=$n" --set time.dt=auto | sed -n "s/^counts *\([0-9]*\) particles.*/\1/p")
  for how in "1 thread" "2 threads" "mpirun -np 1" "mpirun -np 2"; do
    out="$tmp/$n-${how// /_}"
    case "$how" in
      "1 thread") "$latdem" "${case_args[@]}" -q --threads 1 --out "$out" >/dev/null ;;
      "2 threads") "$latdem" "${case_args[@]}" -q --threads 2 --out "$out" >/dev/null ;;
      mpirun*) OMP_NUM_THREADS=1 mpirun -np "${how##* }" "$latdem" "${case_args[@]}" --out "$out" |
                 sed -n 's/^mpi  *of the .* loop, /    (/p' | sed 's/$/)/' >&2 ;;
    esac
    s=$(seconds "$out")
    same=$(cmp -s "$tmp/$n-1_thread/history.csv" "$out/history.csv" && echo yes || echo NO)
    ns=$(/usr/bin/python3 -c "print(f'{1e9 * $s / ($particles * $steps):.2f}')")
    printf "| %s | %s | %.3f | %s | %s |\n" "$particles" "$how" "$s" "$ns" "$same"
  done
done
