#!/usr/bin/env bash
# The main job: sets up (Debian packages), builds Release and runs both benchmarks of the thesis end
# to end: the cart-pole (section 6.1: cases nominal and 1-10, the Åström–Furuta baseline, MuJoCo
# runs, robustness sweeps) -> out/cartpole/report.md, then the biped (section 6.2.3: standing,
# walking at 0.1 / 0.5 / 1.0 / 1.2 m/s, a velocity schedule, the unactuated reference, walk_0.5 on
# MuJoCo) -> out/biped/report.md; each with report.html, figures/, cases/*/ CSV and JSON, report.json.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$(nproc)" --target dyadic
mkdir -p out
./build/apps/dyadic controller show examples/cartpole/cases/nominal.yaml --dot out/cartpole_controller.dot
command -v dot >/dev/null && dot -Tpng out/cartpole_controller.dot -o out/cartpole_controller.png
./build/apps/dyadic report cartpole --out out/cartpole
./build/apps/dyadic report biped --out out/biped
echo "reports: out/cartpole/report.md and out/biped/report.md (and report.html in both); the biped's animations:" \
     "out/biped/animations/*.html; the controller graph: out/cartpole_controller.png"
