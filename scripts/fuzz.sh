#!/usr/bin/env bash
# Builds the libFuzzer harnesses of the input readers (fuzz/, clang, ASan+UBSan) in build-fuzz and
# runs each for SECONDS_PER_READER (default 60), one after the other. Prints the executions per
# reader; exits non-zero if any harness found a crash, hang (> 5 s), leak or out-of-memory.
# Inputs that fail are left in build-fuzz/fuzz-artifacts/; the grown corpora in build-fuzz/fuzz-corpus/.
#   JOBS=N    build jobs (default nproc)
#   FUZZ_BUILD_DIR=DIR  build directory (default build-fuzz)
set -euo pipefail
cd "$(dirname "$0")/.."
secs=${1:-60}
build=${FUZZ_BUILD_DIR:-build-fuzz}
jobs=${JOBS:-$(nproc)}
readers=(model_yaml scenario_yaml matrix_market vector)

cmake -S . -B "$build" -G Ninja -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DDYADIC_FUZZ=ON -DDYADIC_BENCH=OFF >/dev/null
cmake --build "$build" --target fuzz -j "$jobs"

# Seeds: the examples and the readers' error-test inputs (regenerated: they follow the tests), and
# fuzz/corpus/<reader>/, the inputs that once failed (kept as regressions).
rm -rf "$build/fuzz-seeds"
/usr/bin/python3 fuzz/make_seeds.py . "$build/fuzz-seeds"

export ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
mkdir -p "$build/fuzz-logs" "$build/fuzz-artifacts"
failed=()
declare -A execs
for r in "${readers[@]}"; do
  corpus="$build/fuzz-corpus/$r"
  mkdir -p "$corpus"
  dirs=("$corpus" "$build/fuzz-seeds/$r")
  [ -d "fuzz/corpus/$r" ] && dirs+=("fuzz/corpus/$r")
  log="$build/fuzz-logs/$r.log"
  echo "== fuzz_$r, ${secs} s"
  status=0
  "$build/fuzz/fuzz_$r" -max_total_time="$secs" -timeout=5 -rss_limit_mb=2048 -print_final_stats=1 \
    -dict="fuzz/fuzz_$r.dict" -artifact_prefix="$build/fuzz-artifacts/$r-" \
    "${dirs[@]}" >"$log" 2>&1 || status=$?
  execs[$r]=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
  if [ "$status" -ne 0 ]; then
    failed+=("$r")
    tail -n 40 "$log"
  fi
done

echo "== executions per reader (${secs} s each)"
for r in "${readers[@]}"; do printf '  %-14s %s\n' "$r" "${execs[$r]:-?}"; done
if [ ${#failed[@]} -gt 0 ]; then
  echo "FAILED: ${failed[*]} (inputs in $build/fuzz-artifacts/, logs in $build/fuzz-logs/)"
  exit 1
fi
