#!/usr/bin/env bash
# Fuzzes the case-file loader (tests/fuzz/fuzz_case_loader.cpp: parse_case,
# then build_case on small lattices) with libFuzzer for a bounded time.
#
#   scripts/fuzz.sh [SECONDS]        default 60
#   FUZZ_FORK=2 scripts/fuzz.sh 600  N worker processes that go on past a crash
#                                    (-fork=N -ignore_crashes=1), to collect several
#
# Builds build-fuzz/ with clang (-fsanitize=fuzzer-no-link,address,undefined on
# every library, Debug at -O1 so asserts stay on; the harness links
# -fsanitize=fuzzer), seeds from cases/*.toml, fuzz/corpus/ and the earlier
# findings in tests/fuzz/regressions/, uses the
# dictionary tests/fuzz/case.dict, and keeps what it learns in
# build-fuzz/corpus/. Prints the executions and exec/s. Exits non-zero if it
# finds a crash, a sanitizer report, a leak, an input that runs longer than
# 20 s, or one that takes more than 2 GiB; each goes to build-fuzz/artifacts/
# (crash-*, leak-*, timeout-*, oom-*). Replay one with
#   build-fuzz/bin/fuzz_case_loader build-fuzz/artifacts/crash-...
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
case "$seconds" in '' | *[!0-9]*) echo "usage: scripts/fuzz.sh [SECONDS]" >&2; exit 2 ;; esac

# Debian 12's clang is clang 14; libFuzzer and the sanitizer runtimes are in
# libclang-rt-14-dev, clang's OpenMP in libomp-14-dev.
scripts/install-deps.sh clang libclang-rt-14-dev libomp-14-dev

build=build-fuzz
cmake -S . -B "$build" -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link" \
  -DLATDEM_SANITIZE=ON -DLATDEM_FUZZ=ON -DLATDEM_BUILD_TESTS=OFF >/dev/null
cmake --build "$build" -j"$(nproc)" --target fuzz_case_loader

mkdir -p "$build/corpus" "$build/artifacts"
rm -rf "$build/seeds"
mkdir -p "$build/seeds"
cp cases/*.toml "$build/seeds/"
[ -d fuzz/corpus ] && cp fuzz/corpus/* "$build/seeds/"
# What it found before (tests/fuzz/regressions/README.md): each run replays them.
cp tests/fuzz/regressions/*.toml tests/fuzz/regressions/crash-* "$build/seeds/"
find "$build/artifacts" -type f | sort > "$build/artifacts-before.txt"

export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:check_initialization_order=1:strict_init_order=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
args=(-max_total_time="$seconds" -dict=tests/fuzz/case.dict -artifact_prefix="$build/artifacts/"
      -timeout=20 -rss_limit_mb=2048 -max_len=8192 -print_final_stats=1)
[ -n "${FUZZ_FORK:-}" ] && args+=(-fork="$FUZZ_FORK" -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1)
status=0
"$build/bin/fuzz_case_loader" "${args[@]}" "$build/corpus" "$build/seeds" 2>&1 | tee "$build/fuzz.log" || status=$?

# Executions and exec/s: the final statistics, or else (a crash cut the run
# short, or -fork, whose last line gives the rate of the last job only) the
# last status line.
execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$build/fuzz.log" | tail -1)
rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$build/fuzz.log" | tail -1)
if [ -z "$execs" ]; then
  last=$(grep -E '^#[0-9]+' "$build/fuzz.log" | tail -1 || true)
  execs=$(printf '%s\n' "$last" | sed -n 's/^#\([0-9]*\).*/\1/p')
  t=$(printf '%s\n' "$last" | sed -n 's/.* time: \([0-9]*\)s.*/\1/p')
  rate=$(printf '%s\n' "$last" | sed -n 's/.*exec\/s:\{0,1\} \([0-9]*\).*/\1/p')
  # -fork: the whole run's rate from its executions and time.
  [ -z "$t" ] || [ "$t" -eq 0 ] || [ -z "$execs" ] || rate=$((execs / t))
fi
new=$(find "$build/artifacts" -type f | sort | comm -13 "$build/artifacts-before.txt" -)
found=$(printf '%s' "$new" | grep -c . || true)
echo "fuzz: ${execs:-?} executions in up to ${seconds} s, ${rate:-?} exec/s," \
  "corpus $(find "$build/corpus" -type f | wc -l) inputs, ${found} new artifact(s) in $build/artifacts/"
if [ "$found" -gt 0 ]; then
  printf '%s\n' "$new"
  [ "$status" -ne 0 ] || status=1
fi
exit "$status"
