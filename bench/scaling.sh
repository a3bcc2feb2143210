#!/usr/bin/env bash
# Full-step scaling of latdem on this machine (docs/performance.md):
# Simulation::step on the Section 4 plate refined to about 1e4, 1e5, 1e6 and
# 4e6 particles, small and finite kinematics, on 1 and all OpenMP threads,
# against a triad bandwidth measured in the same run on as many threads.
# With --micro, also the Google Benchmark micro-benchmarks of the force
# passes, the velocity-Verlet kernels and the triad, on 1 and 2 threads.
# With --floor, only the Section 4 plate's floor (bench/micro/bench_floor.cpp).
#   bench/scaling.sh [--micro | --floor] [ARGS for latdem_bench_scaling, e.g. --sizes 1e4,1e5 --threads 1,2 --min-time 2]
# Builds in build-bench/ (BUILD_DIR) with -DLATDEM_BUILD_BENCHMARKS=ON; needs
# Debian's libbenchmark-dev (installed here if missing) and about 3.5 GB of memory
# (1 GiB triad arrays, the 4e6-particle plate).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD_DIR:-build-bench}
micro=0
floor=0
if [ "${1:-}" = "--micro" ]; then micro=1; shift; fi
if [ "${1:-}" = "--floor" ]; then floor=1; shift; fi

scripts/install-deps.sh libbenchmark-dev
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DLATDEM_BUILD_BENCHMARKS=ON >/dev/null
cmake --build "$build" -j"$(nproc)" --target latdem_bench_scaling latdem_bench_micro latdem_bench_floor >/dev/null

echo "machine: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores, $(free -g | awk '/^Mem:/ {print $2}') GiB;" \
     "load average $(cut -d' ' -f1-3 /proc/loadavg) (timings need an otherwise idle machine)"
if [ "$floor" -eq 1 ]; then
  "$build/bin/latdem_bench_floor" --benchmark_min_time=1 --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
  exit 0
fi
"$build/bin/latdem_bench_scaling" "$@"
if [ "$micro" -eq 1 ]; then
  echo
  # Medians of 5 repetitions: robust against the odd run another process disturbs.
  "$build/bin/latdem_bench_micro" --benchmark_min_time=0.5 --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
fi
