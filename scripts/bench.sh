#!/usr/bin/env bash
# Sets up (Debian packages), builds Release and runs the solver benchmark report end to end:
# timings of every method per fixture (pinned to one core) and the stiff-weights accuracy table.
# Results: out/bench/{bench_lsq.txt, summary.json, benchmarks.json, accuracy.txt}.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$(nproc)" --target bench_lsq bench_accuracy
out=out/bench
mkdir -p "$out"
pin=""
command -v taskset >/dev/null && pin="taskset -c 0"
echo "== timing one solve per method and fixture (pinned: ${pin:-no})"
$pin ./build/bench/bench_lsq --benchmark_min_time=0.2 --summary_json="$out/summary.json" \
  --benchmark_out="$out/benchmarks.json" --benchmark_out_format=json | tee "$out/bench_lsq.txt"
echo "== correct digits under stiff weights"
$pin ./build/bench/bench_accuracy | tee "$out/accuracy.txt"
echo "report: $out/ (bench_lsq.txt, summary.json, benchmarks.json, accuracy.txt); docs/benchmarks.md explains it"
