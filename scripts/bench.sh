#!/usr/bin/env bash
# Sets up (Debian packages), builds Release and runs the solver benchmark report end to end:
# timings of every method per fixture (pinned to one core) and the stiff-weights accuracy table.
# Results: out/bench/{bench_lsq.txt, summary.json, benchmarks.json, accuracy.txt, dynamics.txt,
# plant.txt, control.txt, biped.txt, soak.txt, soak.json} and a closed-loop run of the biped standing,
# out/biped_standing/ (CSV, JSON, PNG).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$(nproc)" --target bench_lsq bench_accuracy bench_dynamics bench_plant bench_control bench_biped bench_soak dyadic
out=out/bench
mkdir -p "$out"
pin=""
command -v taskset >/dev/null && pin="taskset -c 0"
echo "== timing one solve per method and fixture (pinned: ${pin:-no})"
$pin ./build/bench/bench_lsq --benchmark_min_time=0.2 --summary_json="$out/summary.json" \
  --benchmark_out="$out/benchmarks.json" --benchmark_out_format=json | tee "$out/bench_lsq.txt"
echo "== correct digits under stiff weights"
$pin ./build/bench/bench_accuracy | tee "$out/accuracy.txt"
echo "== dynamics per call: task fill and forward dynamics against MuJoCo's mj_forward"
$pin ./build/bench/bench_dynamics --benchmark_min_time=0.2 | tee "$out/dynamics.txt"
echo "== closed-loop real-time factor, native plant vs MuJoCo"
$pin ./build/bench/bench_plant --benchmark_min_time=0.5 | tee "$out/plant.txt"
echo "== one control cycle of the cart-pole's hierarchical controller, per node, against baselines"
$pin ./build/bench/bench_control --benchmark_repetitions=3 --benchmark_report_aggregates_only=true | tee "$out/control.txt"
echo "== one control cycle of the biped's hierarchical controller, per node, against MuJoCo's mj_inverse"
$pin ./build/bench/bench_biped --benchmark_repetitions=3 --benchmark_report_aggregates_only=true | tee "$out/biped.txt"
echo "== soak: 10^6 control cycles and solves each, cycle-time distribution, allocations, RSS (docs/reliability.md)"
$pin ./build/bench/bench_soak --cycles 1000000 --json "$out/soak.json" | tee "$out/soak.txt"
echo "== the biped standing on both feet under joint PDs (examples/scenarios/biped_standing.yaml)"
./build/apps/dyadic simulate examples/scenarios/biped_standing.yaml --out out/biped_standing --plot
echo "report: $out/ (bench_lsq.txt, summary.json, benchmarks.json, accuracy.txt, dynamics.txt, plant.txt, control.txt, biped.txt, soak.txt, soak.json)"
echo "        out/biped_standing/ (timeseries.csv, events.csv, summary.json, *.png); docs/benchmarks.md explains it"
