#!/usr/bin/env bash
# Runs every benchmark on a Release build and writes
#   build/bench/results.json   flat list of {"name", "value", "unit", ...}
#   BENCHMARKS.md              the same as a table, with machine and date
#   deploy/bench.sh [--quick]  (--quick: fewer repetitions, for a smoke run)
# Timing benchmarks are Google Benchmark binaries in build/bench/ whose
# benchmark names are the metric names (suffix _us/_ms/_ns gives the unit);
# each is run with warm-up and repetitions, and the median is reported with
# the spread (min..max of the repetitions). Other metrics (bitrates, CPU,
# RSS, latency) are written by their own tools as JSON lists into
# build/bench/parts/ and merged here.
set -euo pipefail
cd "$(dirname "$0")/.."
reps=9
case "${1:-}" in
  --quick) reps=3 ;;
  -h|--help) sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
  "") ;;
  *) echo "bench.sh: error: unknown argument '$1' (see --help)" >&2; exit 2 ;;
esac

deploy/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DMIMIC_BUILD_BENCH=ON >/dev/null
cmake --build build -j"$(nproc)"
out=build/bench
mkdir -p "$out/raw" "$out/parts"
rm -f "$out"/raw/*.json "$out"/parts/*.json

for exe in "$out"/*_bench; do
  [ -x "$exe" ] || continue
  name=$(basename "$exe")
  echo "bench: $name"
  deploy/with-display.sh "$exe" --benchmark_repetitions="$reps" --benchmark_min_warmup_time=0.2 \
         --benchmark_out="$out/raw/$name.json" --benchmark_out_format=json >/dev/null
done

# Metric producers beyond Google Benchmark register here as they land:
# each writes a JSON list into $out/parts/.
for script in deploy/bench.d/*.sh; do
  [ -f "$script" ] || continue
  echo "bench: $(basename "$script")"
  bash "$script" "$out/parts"
done

python3 deploy/bench_collect.py "$out" BENCHMARKS.md
