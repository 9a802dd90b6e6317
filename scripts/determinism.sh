#!/usr/bin/env bash
# Determinism across builds (docs/reliability.md): the same scenarios run with two builds of
# dyadic (e.g. Release and ASan+UBSan) must give byte-identical time series and events. Usage:
#   bash scripts/determinism.sh BUILD_A BUILD_B
# BUILD_*: build directories with apps/dyadic. Exit 1 on the first difference, naming the file,
# the first differing line and column.
set -euo pipefail
cd "$(dirname "$0")/.."
a=$1/apps/dyadic b=$2/apps/dyadic
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# A noisy cart-pole run (seeded sensor noise), the walking biped (contacts, impacts, friction).
scenarios=(examples/cartpole/cases/case7.yaml examples/biped/cases/walk_0.5.yaml)
status=0
for sc in "${scenarios[@]}"; do
  name=$(basename "$sc" .yaml)
  "$a" simulate "$sc" --out "$work/a_$name" --quiet
  "$b" simulate "$sc" --out "$work/b_$name" --quiet
  for f in timeseries.csv events.csv; do
    if cmp -s "$work/a_$name/$f" "$work/b_$name/$f"; then
      echo "determinism: $name $f identical ($(wc -l < "$work/a_$name/$f") lines)"
    else
      line=$(cmp "$work/a_$name/$f" "$work/b_$name/$f" | sed -n 's/.* line \([0-9]*\).*/\1/p')
      header=$(head -1 "$work/a_$name/$f")
      col=$(paste -d'\n' <(sed -n "${line}p" "$work/a_$name/$f" | tr ',' '\n') <(sed -n "${line}p" "$work/b_$name/$f" | tr ',' '\n') |
            awk 'NR%2==1{x=$0} NR%2==0{if(x!=$0){print NR/2; exit}}')
      echo "determinism: $name $f differs first at line $line, column $col ($(echo "$header" | cut -d, -f"$col"))" >&2
      status=1
    fi
  done
done
exit $status
