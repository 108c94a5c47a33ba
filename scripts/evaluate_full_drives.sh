#!/usr/bin/env bash
# The Figure 55 tables and the grid-mode comparison at equal completeness on
# the full-length sample drives (scripts/make_full_drives.sh makes them), as
# reported in docs/pgrid.md. Writes OUT/*.txt and OUT/*.json.
#
# Usage: scripts/evaluate_full_drives.sh [OUT]     (default: out/full_tables)
# Env:   DIGIHEAD_CLI (default build/app/digihead-cli)
set -euo pipefail
cd "$(dirname "$0")/.."
CLI="${DIGIHEAD_CLI:-build/app/digihead-cli}"
OUT="${1:-out/full_tables}"
F=sample_drives/full
for n in city mountain_up mountain_down; do
  [ -f "$F/$n/drive.json" ] || { echo "missing $F/$n: run scripts/make_full_drives.sh first" >&2; exit 1; }
done
mkdir -p "$OUT"
tests=(--test "$F/city:$F/city" --test "$F/mountain_up:$F/mountain_up" --test "$F/mountain_down:$F/mountain_down"
       --test "$F/mountain_up:$F/mountain_down" --test "$F/mountain_up:$F/city")
pairs=("mountain_up mountain_up" "mountain_up mountain_down" "city city" "mountain_up city")
# The other camera mount, when it has been generated (scripts/make_full_drives.sh city_mount2).
if [ -f "$F/city_mount2/drive.json" ]; then
  tests+=(--test "$F/city:$F/city_mount2")
  pairs+=("city city_mount2")
else
  echo "note: $F/city_mount2 is missing; its cross-mount rows are left out" >&2
fi
for gold in annotations truth; do
  "$CLI" evaluate-grids "${tests[@]}" --gold "$gold" --grid-mode thesis,single,shrink | tee "$OUT/figure55_$gold.txt"
done
# Modes at equal completeness (accuracy at 40-80 % completeness), thesis and honest protocols.
for p in "${pairs[@]}"; do
  read -r a b <<< "$p"
  "$CLI" sweep --train "$F/$a" --test "$F/$b" --csv "$OUT/sweep_${a}_${b}.csv" > "$OUT/sweep_${a}_${b}.txt"
done
echo "tables in $OUT"
