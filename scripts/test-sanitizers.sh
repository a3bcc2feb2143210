#!/usr/bin/env bash
# Builds everything in build-asan/ with AddressSanitizer + UndefinedBehaviorSanitizer
# (-DLATDEM_SANITIZE=ON, Debug at -O1 -g1 so asserts stay on and
# reports have file:line, warnings still errors; for the ISA below the one
# the normal suite runs, see isa_flags) and runs the whole ctest suite under them. Exits non-zero on any sanitizer
# report, in a test executable or in a latdem binary a CLI test starts.
#
#   scripts/test-sanitizers.sh [CTEST ARGS...]   e.g. -R Fracture, or -E 'a|b'
#
# A sanitizer report fails the run three ways, so that none is lost in a
# latdem process a CLI test starts and whose output it keeps to itself:
#  - the process exits with status 86 (exitcode=86), which no latdem command
#    uses, so a CLI test expecting status 0, 1, 2 or 3 fails on it;
#  - ASan and LSan reports also go to files in build-asan/sanitizer-logs/
#    (log_path), printed at the end; any file there fails the run;
#  - UBSan, linked beside ASan, ignores log_path and writes to stderr: the
#    script looks for "runtime error:" in everything the tests printed
#    (build-asan/Testing/Temporary/LastTest.log).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
scripts/install-deps.sh

build=build-asan
logs="$root/$build/sanitizer-logs"
rm -rf "$logs"
mkdir -p "$logs"

# halt_on_error: stop at the first report. detect_leaks: LeakSanitizer at exit.
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:exitcode=86:check_initialization_order=1:strict_init_order=1:detect_stack_use_after_return=1:log_path=$logs/asan:log_exe_name=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:exitcode=86"
# No LeakSanitizer suppressions: GCC's libgomp reports no leak at exit here.

# The vector passes exist in AVX-512, AVX2 and baseline versions and the
# normal suite (scripts/test.sh) runs the one this CPU picks. This build runs
# the next one down: on an AVX-512 CPU everything is built for AVX2
# (x86-64-v3) without the runtime versions; on an AVX2 CPU, for the baseline.
isa_flags=""
if grep -qw avx512f /proc/cpuinfo; then
  isa_flags="-march=x86-64-v3 -DLATDEM_NO_TARGET_CLONES"
elif grep -qw avx2 /proc/cpuinfo; then
  isa_flags="-DLATDEM_NO_TARGET_CLONES"
fi
echo "sanitizer build: CXXFLAGS ${isa_flags:-(none)}"

start=$(date +%s)
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" -DCMAKE_CXX_FLAGS="$isa_flags" \
  -DLATDEM_SANITIZE=ON -DLATDEM_WERROR=ON -DCMAKE_EXPORT_COMPILE_COMMANDS=OFF -DLATDEM_PYTHON=OFF >/dev/null
# The build runs each test executable once (gtest_discover_tests), under the sanitizers too.
cmake --build "$build" -j"$(nproc)"
built=$(date +%s)

# Tests left out (they pass without sanitizers and run in scripts/test.sh):
# the two checkpoint tests that race the process on a clock. They signal the
# latdem process a fixed time after starting it (SIGTERM after 100 ms; twelve
# SIGKILLs 20-160 ms in, each expecting some checkpoint to have been written),
# and under ASan latdem starts and steps several times slower: on a loaded
# 2-core machine the SIGTERM can land before main() runs at all (the handler
# is installed right after the command line is parsed; exit 143 before that)
# and the kills land before the first checkpoint is complete ("no usable
# checkpoint"). They passed here on a quiet machine and failed on a busy one.
# The other checkpoint tests (damaged files, write failure) run here.
# The golden runs labelled golden-slow (tests/CMakeLists.txt) stay out too:
# full fracture runs of 5-40 s each, several times that under ASan; the
# fast golden runs stay in, and check the bits on this build's ISA.
# So do the longest accuracy runs (20-36 s each here), whose code shorter
# tests below run too: the paper's plate against the FEM and against the
# shipped results (golden.paper-plate, paper-plate-fem, plate-finite run its
# DEM and FEM in both kinematics), the straight crack at L and L/2
# (TriangleSoftening.EveryCurveTakesGf runs the same law and bar), the
# quasi-static wall (golden.plate-damping, FemReference.DampedStatic...) and
# the 65k random lattice breaking (golden.random-breaking; threads:
# ThreadDeterminism.*), and the saw-tooth's straight crack and its approach
# to the dynamic peak (SawToothAnalysis.*: the saw-tooth's unit tests, the
# static solver's and the threads' beam by saw-tooth run its code), the
# paper's plate by the FEM (golden.paper-plate-fem, 24 s here: the
# FemReference tests run the same elements) and the two seeds' plates
# broken twice each (Fracture.EqualSeeds..., 34 s: the other Fracture
# tests break the same plate). They kept CI above its 30 minutes.
# Time on 2 cores: build about 8 minutes, the suite about 7.
excluded=(
  'Checkpoints\.SigtermWritesACheckpointExitsZeroAndTheRunResumes'
  'Checkpoints\.TwelveKillNinesAtRandomMomentsThenResumesEndBitwiseAsTheUninterruptedRun'
  'FemReference\.PapersDemAgreesWithFemAtNuOneThirdToTheMeasuredTolerance'
  'PlateElasticExpected\.BothKinematicsReproduceTheShippedResults'
  'TriangleSoftening\.AStraightCrackTakesGfPerUnitAreaAtLAndHalfL'
  'SawToothAnalysis\.AStraightCrackTakesGfPerUnitAreaAtLAndHalfL'
  'SawToothAnalysis\.ApproachesTheSlowDynamicRunsPeakAsTheTeethGrowInNumber'
  'QuasiStatic\.HalvingTheLoadingRateChangesThePeakReactionByLessThanTwoPercentAndGivesTheStaticOne'
  'golden\.random-65k-breaking(-2-threads)?$'
  'golden\.paper-plate-fem$'
  'Fracture\.EqualSeedsGiveIdenticalBreakLogsAndDifferentSeedsDifferentOnes'
)
exclude_args=()
if [ ${#excluded[@]} -gt 0 ]; then
  exclude_args=(-E "$(IFS='|'; echo "${excluded[*]}")")
fi

status=0
(cd "$build" && ctest -j"$(nproc)" --output-on-failure --timeout 1200 -LE golden-slow "${exclude_args[@]}" "$@") || status=$?
done_at=$(date +%s)

reports=$(find "$logs" -type f | sort)
if [ -n "$reports" ]; then
  echo "=== sanitizer reports (build-asan/sanitizer-logs) ==="
  for f in $reports; do
    echo "--- $f"
    cat "$f"
  done
  [ "$status" -ne 0 ] || status=86
fi
if grep -n -E ': runtime error: |ERROR: (Address|Leak)Sanitizer' "$build"/Testing/Temporary/LastTest*.log; then
  echo "=== UndefinedBehaviorSanitizer reports above (from $build/Testing/Temporary/LastTest.log) ==="
  [ "$status" -ne 0 ] || status=86
fi
echo "sanitizers: build $((built - start)) s, tests $((done_at - built)) s, status $status"
exit "$status"
