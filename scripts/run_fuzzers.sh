#!/bin/sh
# Runs every libFuzzer target of tests/fuzz for SECONDS each, one at a time,
# from the checked-in seed corpus (docs/reliability.md). Build first:
#   cmake -S . -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=RelWithDebInfo \
#         -DDIGIHEAD_BUILD_GUI=OFF -DDIGIHEAD_BUILD_TESTS=OFF -DDIGIHEAD_BUILD_FUZZERS=ON
#   cmake --build build-fuzz --target fuzz_csv fuzz_drive_json fuzz_mask fuzz_pgrids fuzz_accel_model
# Usage: scripts/run_fuzzers.sh [SECONDS=10] [BUILD=build-fuzz]
# Exits non-zero at the first target that crashes (the input is left in WORK/<target>/crash-*).
set -eu
seconds=${1:-10}
build=${2:-build-fuzz}
root=$(cd "$(dirname "$0")/.." && pwd)
work=${FUZZ_WORK:-$(mktemp -d)}
export TMPDIR=${TMPDIR:-/dev/shm}
for n in csv drive_json mask pgrids accel_model; do
  mkdir -p "$work/$n"
  echo "fuzz_$n: ${seconds}s"
  "$root/$build/tests/fuzz/fuzz_$n" -max_total_time="$seconds" -jobs=1 -workers=1 -print_final_stats=1 \
    -artifact_prefix="$work/$n/" "$work/$n" "$root/tests/fuzz/corpus/$n" 2>&1 | grep -E "DONE|number_of_executed_units|ERROR|SUMMARY" || true
  if ls "$work/$n"/crash-* >/dev/null 2>&1; then echo "fuzz_$n crashed: $(ls "$work/$n"/crash-*)"; exit 1; fi
done
