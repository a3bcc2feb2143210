#!/usr/bin/env bash
# The static solver's table in docs/performance.md and docs/statics.md:
# the elastic solve at scale (plate-with-hole, random lattice,
# triangle_springs), and sequentially linear analysis (SLA) with the factor
# updated by each break against factorised afresh, beside the case's slow
# dynamic run, on one thread. Needs the benchmarks built:
#   cmake -S . -B build-bench -DLATDEM_BUILD_BENCHMARKS=ON && cmake --build build-bench -j
#   bench/statics.sh [build-bench] [--large]     (--large adds 1.2e6 particles: ~80 s, 4 GB)
set -euo pipefail
build=${1:-build-bench}
here=$(cd "$(dirname "$0")/.." && pwd)
bench="$build/bin/latdem_bench_statics"
latdem="$build/bin/latdem"
spacings=(0.001 0.00063 0.0004)
[[ " $* " == *" --large "* ]] && spacings+=(0.0002)
field() { sed -n "s/.* $1=\([^ ]*\).*/\1/p"; }

echo "| particles | static solve, s | peak RSS, GiB |"
echo "|---|---|---|"
for s in "${spacings[@]}"; do
  line=$("$bench" elastic "$s")
  echo "| $(field particles <<<"$line") | $(field solve_s <<<"$line") | $(field peak_rss_gib <<<"$line") |"
done

echo
echo "| case | how | particles | events | factorisations | seconds | ms an event | peak load, N |"
echo "|---|---|---|---|---|---|---|---|"
sla_row() {  # case events mode [KEY=VALUE ...]
  local name=$1 events=$2 mode=$3
  shift 3
  line=$("$bench" sla "$here/cases/$name.toml" "$events" "$mode" "$@")
  echo "| $name $* | SLA, $mode | $(field particles <<<"$line") | $(field events <<<"$line") | $(field factorisations <<<"$line") | $(field sla_s <<<"$line") | $(field per_event_ms <<<"$line") | $(field peak_load_N <<<"$line") |"
}
sla_row notched-beam-3pb-fracture 1000 update stop.load_fraction=0.3
sla_row notched-beam-3pb-fracture 1000 refactor stop.load_fraction=0.3
sla_row griffith-centre-crack 1000 update stop.load_fraction=0.3
sla_row notched-beam-3pb-fracture 1000 update lattice.spacing=0.00073
# The same notched beam by explicit dynamics (its slow wall and damping), whole run.
out=$(mktemp -d)
start=$(date +%s.%N)
"$latdem" run "$here/cases/notched-beam-3pb-fracture.toml" --out "$out/dyn" -q --threads 1 --set stop.load_fraction=0.3 >/dev/null
end=$(date +%s.%N)
peak=$(python3 -c "
import csv
rows = list(csv.DictReader(open('$out/dyn/history.csv')))
print(round(max(abs(float(r['load_Ry'])) for r in rows), 1))")
echo "| notched-beam-3pb-fracture | dynamic (0.01 m/s, damping 1000/s) | | | | $(python3 -c "print(round($end - $start, 2))") | | $peak |"
rm -rf "$out"
