#!/usr/bin/env bash
# latdem against LAMMPS on the paper's Section 4 plate (cases/plate-elastic.toml,
# 4681 particles, 13716 springs, 44069 steps; or the case CASE names, e.g. its
# random-lattice twin cases/plate-elastic-random.toml, whose triangle_springs
# couplings LAMMPS runs as class2 angles) with finite kinematics, on this
# machine, in one go:
#   1. installs Debian's lammps if `lmp` is missing (apt-get), builds latdem (Release, build-bench/)
#   2. exports the case with `latdem export lammps`, runs latdem on 1 thread and
#      on all cores (--threads), and LAMMPS on 1 process and on 2 (MPI, or
#      OpenMP threads if the package has them)
#   3. checks that every LAMMPS history agrees with latdem's: max |difference|
#      of u_E (E_ux), q_E (E_uy) and R_AB (AB_Rx) (or the HISTORY_COLUMNS given) <= 1e-6
#      of each one's peak |value| over the run; stops with exit status 1 otherwise
#   4. prints the wall times (best of REPEATS runs): the step loop's time
#      (latdem: summary.json wall_time_s; LAMMPS: the sum of its "Loop time"
#      lines) and the whole process, and the ratios to latdem on 1 thread
# Results: results/compare-lammps/ (or OUT_DIR). Environment: REPEATS (default 3),
# BUILD_DIR (default build-bench), CASE (default cases/plate-elastic.toml),
# HISTORY_COLUMNS (history columns compared, default "E_ux E_uy AB_Rx"), OUT_DIR,
# EXTRA_SET (more --set overrides for both codes, e.g.
# EXTRA_SET="lattice.subdivisions=252 time.dt=auto", or for the random twin
# CASE=cases/plate-elastic-random.toml EXTRA_SET="lattice.spacing=1.0e-3 time.end_time=1.0e-4").
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
repeats=${REPEATS:-3}
build=${BUILD_DIR:-build-bench}
out=${OUT_DIR:-$root/results/compare-lammps}
case "$out" in /*) ;; *) out=$root/$out ;; esac
case_file=${CASE:-cases/plate-elastic.toml}
read -r -a columns <<< "${HISTORY_COLUMNS:-E_ux E_uy AB_Rx}"

# ---- 1. LAMMPS and latdem ---------------------------------------------------
if ! command -v lmp >/dev/null 2>&1; then
  echo "== installing lammps (Debian package)"
  scripts/install-deps.sh lammps openmpi-bin
fi
lmp_help=$(lmp -h)
lmp_version=$(printf '%s\n' "$lmp_help" | sed -n 's/^Large-scale Atomic\/Molecular Massively Parallel Simulator - //p' | head -1)
parallel=""
if printf '%s\n' "$lmp_help" | grep -q '^MPI v' && ! printf '%s\n' "$lmp_help" | grep -qi 'MPI STUBS'; then
  if ! command -v mpirun >/dev/null 2>&1; then
    scripts/install-deps.sh openmpi-bin || true
  fi
  command -v mpirun >/dev/null 2>&1 && parallel="mpi"
fi
if [ -z "$parallel" ] && printf '%s\n' "$lmp_help" | awk '/^Installed packages/{f=1} /^List of individual/{f=0} f' | grep -qw OPENMP; then
  parallel="omp"
fi

echo "== building latdem (Release, $build/)"
scripts/install-deps.sh
# With MPI where Open MPI is installed: latdem on 2 ranks beside LAMMPS on 2.
mpi_build=OFF
command -v mpicxx >/dev/null 2>&1 && command -v mpirun >/dev/null 2>&1 && mpi_build=ON
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DLATDEM_MPI=$mpi_build >/dev/null
cmake --build "$build" -j"$(nproc)" --target latdem_cli >/dev/null
latdem=$root/$build/bin/latdem

# ---- 2. export and runs -----------------------------------------------------
sets=(--set springs.kinematics=finite --set output.vtu=false)
for s in ${EXTRA_SET:-}; do sets+=(--set "$s"); done
rm -rf "$out"
mkdir -p "$out"
timed() { python3 bench/timed.py "$@"; }
field() { python3 -c "import json,sys; print(json.loads(sys.argv[1])[sys.argv[2]])" "$1" "$2"; }
loop_time() { awk '/^Loop time of/ {s += $4} END {printf "%.3f\n", s}' "$1"; }

# Each timed run appends "loop_s process_s others_cpu_s" to $out/NAME.runs.
# latdem on 1 thread, and on all cores (--threads; the step uses the threads
# only from 30000 particles on: SimulationSetup::parallel_from_particles).
latdem_threads=(1)
[ "$(nproc)" -gt 1 ] && latdem_threads+=("$(nproc)")
for th in "${latdem_threads[@]}"; do
  name=latdem-t$th
  for r in $(seq "$repeats"); do
    t=$(timed --stdout "$out/$name.out" -- "$latdem" run "$case_file" "${sets[@]}" --threads "$th" --out "$out/$name" -q)
    [ "$(field "$t" rc)" -eq 0 ] || { cat "$out/$name.out" >&2; echo "latdem failed" >&2; exit 1; }
    loop=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['wall_time_s'])" "$out/$name/summary.json")
    echo "$loop $(field "$t" wall_s) $(field "$t" others_cpu_s)" >> "$out/$name.runs"
    echo "   latdem --threads $th run $r: step loop $loop s, process $(field "$t" wall_s) s (other processes: $(field "$t" others_cpu_s) s CPU)"
  done
done

mpirun_flags=()
[ "$(id -u)" -ne 0 ] || mpirun_flags+=(--allow-run-as-root)
# latdem on 2 MPI ranks, one thread each: its history must be latdem's on 1 thread, byte for byte.
if [ "$mpi_build" = ON ]; then
  name=latdem-np2
  for r in $(seq "$repeats"); do
    t=$(timed --stdout "$out/$name.out" -- env OMP_NUM_THREADS=1 mpirun "${mpirun_flags[@]}" -np 2 "$latdem" run "$case_file" \
      "${sets[@]}" --out "$out/$name" -q)
    [ "$(field "$t" rc)" -eq 0 ] || { cat "$out/$name.out" >&2; echo "latdem on 2 ranks failed" >&2; exit 1; }
    cmp -s "$out/latdem-t1/history.csv" "$out/$name/history.csv" ||
      { echo "compare-lammps: FAILED: latdem on 2 ranks is not bitwise latdem on 1 thread" >&2; exit 1; }
    loop=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['wall_time_s'])" "$out/$name/summary.json")
    echo "$loop $(field "$t" wall_s) $(field "$t" others_cpu_s)" >> "$out/$name.runs"
    echo "   latdem on 2 MPI ranks run $r: step loop $loop s, process $(field "$t" wall_s) s, history bitwise latdem's"
  done
fi
run_lammps() {  # run_lammps NAME NPROC
  local name=$1 np=$2 dir=$out/$1
  "$latdem" export lammps "$case_file" "$dir" "${sets[@]}" > "$out/$name-export.out"
  local cmd=(lmp -in in.latdem -screen none -log log.lammps)
  if [ "$np" -gt 1 ] && [ "$parallel" = mpi ]; then cmd=(mpirun "${mpirun_flags[@]}" -np "$np" "${cmd[@]}"); fi
  if [ "$np" -gt 1 ] && [ "$parallel" = omp ]; then cmd+=(-sf omp -pk omp "$np"); fi
  echo "   command: (cd $dir && ${cmd[*]})"
  for r in $(seq "$repeats"); do
    rm -f "$dir/lammps-history.txt" "$dir/log.lammps"
    local t
    t=$(timed --cwd "$dir" --stdout "$dir/lmp.out" -- "${cmd[@]}")
    [ "$(field "$t" rc)" -eq 0 ] || { echo "LAMMPS failed: see $dir/lmp.out and $dir/log.lammps" >&2; exit 1; }
    local loop
    loop=$(loop_time "$dir/log.lammps")
    echo "$loop $(field "$t" wall_s) $(field "$t" others_cpu_s)" >> "$out/$name.runs"
    echo "   $name run $r: loop $loop s, process $(field "$t" wall_s) s (other processes: $(field "$t" others_cpu_s) s CPU)"
  done
}
echo "== LAMMPS $lmp_version, 1 process"
run_lammps lammps-np1 1
if [ -n "$parallel" ]; then
  echo "== LAMMPS, 2 processes ($parallel)"
  run_lammps lammps-np2 2
else
  echo "== this LAMMPS has neither MPI nor OpenMP: no 2-process run"
fi

# ---- 3. the histories must agree --------------------------------------------
echo "== $case_file: histories (${columns[*]}; tolerance 1e-6 of the peak)"
compared=0
for name in lammps-np1 lammps-np2; do
  [ -f "$out/$name.runs" ] || continue
  compared=$((compared + 1))
  echo "-- $name"
  if ! python3 bench/compare_histories.py --tolerance 1e-6 "$out/latdem-t1/history.csv" "$out/$name/lammps-history.txt" \
      "${columns[@]}"; then
    echo "compare-lammps: FAILED: the LAMMPS history ($name) disagrees with latdem's; timings are meaningless" >&2
    exit 1
  fi
done
[ "$compared" -gt 0 ] || { echo "compare-lammps: FAILED: no LAMMPS history to compare" >&2; exit 1; }

# ---- 4. timings --------------------------------------------------------------
echo
lattice_counts=$(python3 -c "import json,sys; l=json.load(open(sys.argv[1]))['lattice']; print(l['particles'], 'particles,', l['springs'], 'springs,', l['triangles'], 'triangles')" "$out/latdem-t1/summary.json" 2>/dev/null || true)
echo "== $case_file: $lattice_counts; $(sed -n 's/^\([0-9]*\) angles$/\1 LAMMPS angles/p' "$out/lammps-np1/lattice.data" | head -1)"
echo "   LAMMPS data file $(du -m "$out/lammps-np1/lattice.data" | cut -f1) MB, read_data (1 process):$(sed -n 's/^ *read_data CPU = / /p' "$out/lammps-np1/log.lammps" | head -1)"
echo "== $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores; best of $repeats runs (by step-loop time)"
python3 - "$out" <<'PY'
import os, sys
out = sys.argv[1]
def best(name):
    path = os.path.join(out, name + ".runs")
    if not os.path.exists(path):
        return None
    runs = [tuple(map(float, line.split())) for line in open(path) if line.strip()]
    return min(runs)  # the fastest step loop, with its process time and the others' CPU
lat = best("latdem-t1")
print("| code | processes or threads | step loop (s) | whole process (s) | time / latdem on 1 thread (loop) | time / latdem on 1 thread (process) | other processes' CPU (s) |")
print("|---|---:|---:|---:|---:|---:|---:|")
disturbed = False
for name, code, n in [("latdem-t1", "latdem", 1)] + [(f"latdem-t{t}", "latdem", t) for t in range(2, 257)] + \
        [("latdem-np2", "latdem (MPI)", 2), ("lammps-np1", "LAMMPS", 1), ("lammps-np2", "LAMMPS", 2)]:
    b = best(name)
    if b is None:
        continue
    disturbed = disturbed or b[2] > 0.05 * b[1]
    ratio = "1" if name == "latdem-t1" else (f"{b[0] / lat[0]:.2f}", f"{b[1] / lat[1]:.2f}")
    r0, r1 = (ratio, ratio) if ratio == "1" else ratio
    unit = "thread" if code == "latdem" else "process"  # latdem (MPI) and LAMMPS: processes
    print(f"| {code} | {n} {unit if n == 1 else unit + ('es' if unit == 'process' else 's')} | {b[0]:.3f} | {b[1]:.3f} | {r0} | {r1} | {b[2]:.1f} |")
if disturbed:
    print("\nwarning: other processes used more than 5 % of a run's time in CPU: the timings are disturbed; rerun on an idle machine")
PY
