#!/usr/bin/env bash
# The main job: sets up (Debian packages), builds Release and runs the cart-pole benchmark of the
# thesis end to end (cases nominal and 1-10, the Åström–Furuta baseline, MuJoCo runs, robustness
# sweeps): out/cartpole/report.md (+ report.html, figures/, cases/*/ CSV and JSON, report.json).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$(nproc)" --target dyadic
mkdir -p out
./build/apps/dyadic controller show examples/cartpole/cases/nominal.yaml --dot out/cartpole_controller.dot
command -v dot >/dev/null && dot -Tpng out/cartpole_controller.dot -o out/cartpole_controller.png
./build/apps/dyadic report cartpole --out out/cartpole
echo "report: out/cartpole/report.md (and report.html); the controller graph: out/cartpole_controller.png"
