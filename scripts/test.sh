#!/usr/bin/env bash
# Sets up (Debian packages), builds Release and ASan+UBSan (Ninja), checks the source-generating rules
# under Unix Makefiles, and runs every test in both builds.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
jobs=$(nproc)
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$jobs"
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDYADIC_SANITIZE=ON -DDYADIC_BENCH=OFF
cmake --build build-asan -j "$jobs"
echo "== the Unix Makefiles generator under make -j: the rules that generate sources (scripts/makefiles-check.sh)"
JOBS="$jobs" bash scripts/makefiles-check.sh build-make
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
echo "== tests, Release build"
ctest --test-dir build --output-on-failure -j "$jobs"
echo "== tests, ASan+UBSan build"
ctest --test-dir build-asan --output-on-failure -j "$jobs"
echo "== determinism: the Release and the ASan+UBSan build give byte-identical runs (scripts/determinism.sh)"
bash scripts/determinism.sh build build-asan
echo "== fuzzing the input readers, 45 s each (scripts/fuzz.sh; longer runs: docs/reliability.md)"
bash scripts/fuzz.sh 45
