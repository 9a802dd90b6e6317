#!/usr/bin/env bash
# The build under CMake's default generator (Unix Makefiles) with parallel make, limited to the
# rules that generate sources: the solver registry and the straight-line solvers of the fixtures
# (tests/CMakeLists.txt, tools/codegen_fixtures) and the commit file of `dyadic` (apps/). Ninja
# orders these rules differently from make, so the Ninja builds of scripts/test.sh cannot catch a
# race among them: each per-fixture rule once wrote into a directory only the registry rule created,
# and `make -j` ran it first. This script configures a fresh tree (default: build-make), builds the
# generator, then has make run each fixture's rule alone (so a rule that relies on another one's
# directory fails every time, not only when make happens to order it so) and finally builds the
# generated-solver library and the commit file with -j. Exit status non-zero on any failure.
# Usage: bash scripts/makefiles-check.sh [DIR]   (JOBS=N: make's parallelism, default and minimum 2)
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${1:-build-make}
jobs=${JOBS:-2}
((jobs >= 2)) || jobs=2
start=$SECONDS
rm -rf "$dir"
mkdir -p "$dir"
cmake -S . -B "$dir" -G "Unix Makefiles" -DCMAKE_BUILD_TYPE=Release -DDYADIC_BENCH=OFF >"$dir/configure.log" 2>&1 ||
  { cat "$dir/configure.log"; exit 1; }
cmake --build "$dir" --target codegen_fixtures -j "$jobs" >/dev/null
# The fixtures as tests/CMakeLists.txt lists them (set(DYADIC_FIXTURES ...), up to the closing parenthesis).
fixtures=$(sed -n '/^set(DYADIC_FIXTURES/,/)/p' tests/CMakeLists.txt | sed 's/set(DYADIC_FIXTURES//' | tr -d '()')
[[ -n "${fixtures// /}" ]] || { echo "makefiles-check: no fixtures found in tests/CMakeLists.txt" >&2; exit 1; }
gen="$dir/tests/generated"
n=0
for f in $fixtures; do
  # One rule alone, from the target's own makefile (the generated directory may not exist yet).
  rm -rf "$gen"
  (cd "$dir" && make -s -f tests/CMakeFiles/dyadic_generated_fixtures.dir/build.make "tests/generated/solve_$f.cpp") >/dev/null ||
    { echo "makefiles-check: the rule for tests/generated/solve_$f.cpp fails when it runs alone" >&2; exit 1; }
  [[ -s "$gen/solve_$f.cpp" ]] || { echo "makefiles-check: $gen/solve_$f.cpp was not written" >&2; exit 1; }
  n=$((n + 1))
done
rm -rf "$gen"
cmake --build "$dir" --target dyadic_generated_fixtures dyadic_build_commit -j "$jobs" >/dev/null
for f in $fixtures; do [[ -s "$gen/solve_$f.cpp" ]] || { echo "makefiles-check: $gen/solve_$f.cpp missing" >&2; exit 1; }; done
[[ -s "$gen/dyadic_generated/fixtures.hpp" && -s "$dir/apps/build_commit.cpp" ]] ||
  { echo "makefiles-check: the registry or the commit file is missing" >&2; exit 1; }
echo "makefiles-check: Unix Makefiles, make -j$jobs: $n fixture rules alone and the generated sources built ($((SECONDS - start)) s)"
