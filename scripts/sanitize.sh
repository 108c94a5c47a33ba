#!/usr/bin/env bash
# The full AddressSanitizer + UndefinedBehaviorSanitizer run of the test suite
# (docs/reliability.md, "Sanitizers"). Too slow for every CI run; run it
# nightly or before a release. Configures the `asan` preset (build-asan/),
# builds the core tests (one executable per stage) and the CLI they call, and
# runs every core test.
#
#   scripts/sanitize.sh                 core tests (GUI off)
#   scripts/sanitize.sh --widgets       core and widget tests (Qt; headless)
#   scripts/sanitize.sh --ci-subset     what CI runs: the loader/writer tests only
#                                       (digihead_loader_tests), built at -O0 in build-asan-ci/
#   scripts/sanitize.sh -- --gtest_filter='BadFiles.*'   arguments for the test binaries
#   JOBS=1 scripts/sanitize.sh          build jobs (default: all cores)
#
# Exits non-zero on any sanitizer report (leaks included) or failed test.
# Known leaks inside third-party libraries are suppressed in
# tests/sanitizers/lsan.supp (each entry says why); none are in our code.
set -euo pipefail
cd "$(dirname "$0")/.."

widgets=OFF
subset=OFF
if [[ "${1:-}" == "--widgets" ]]; then
  widgets=ON
  shift
elif [[ "${1:-}" == "--ci-subset" ]]; then
  subset=ON
  shift
fi
if [[ "${1:-}" == "--" ]]; then shift; fi

if [[ "$subset" == ON ]]; then
  # -O0 without debug info: a third of -O1's build time, the same checks; the
  # loader tests are small, so the slower code costs seconds.
  dir=build-asan-ci
  cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE= -DDIGIHEAD_BUILD_GUI=OFF -DDIGIHEAD_SANITIZER_SUBSET=ON \
    -DCMAKE_CXX_FLAGS="-O0 -fsanitize=address,undefined -fno-omit-frame-pointer" \
    -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" >/dev/null
  time cmake --build "$dir" -j "${JOBS:-$(nproc)}" --target digihead_loader_tests
else
  dir=build-asan
  targets=(digihead_core_tests digihead-cli)
  [[ "$widgets" == ON ]] && targets+=(digihead_widgets_tests)
  cmake --preset asan -DDIGIHEAD_BUILD_GUI="$widgets"
  time cmake --build build-asan -j "${JOBS:-$(nproc)}" --target "${targets[@]}"
fi

# The CLI that the tests start inherits these, so it runs checked too.
# fast_unwind_on_malloc=0: OpenCV and libgphoto2 have no frame pointers, and
# the suppressions (tests/sanitizers/lsan.supp) need whole allocation stacks.
export ASAN_OPTIONS="detect_leaks=1:fast_unwind_on_malloc=0"
export LSAN_OPTIONS="suppressions=$PWD/tests/sanitizers/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"

# One shard per core, in parallel (as ctest -j would); each shard's log is kept.
run_sharded() {
  local binary=$1 name=$2
  shift 2
  local shards=${SHARDS:-$(nproc)} pids=() failed=0
  for ((i = 0; i < shards; i++)); do
    GTEST_TOTAL_SHARDS=$shards GTEST_SHARD_INDEX=$i "$binary" "$@" > "$dir/sanitize-$name-$i.log" 2>&1 &
    pids+=($!)
  done
  for ((i = 0; i < shards; i++)); do
    if ! wait "${pids[$i]}"; then
      echo "sanitize: $name shard $i failed, see $dir/sanitize-$name-$i.log" >&2
      tail -30 "$dir/sanitize-$name-$i.log" >&2
      failed=1
    fi
  done
  grep -h -E '^\[  (PASSED|FAILED) ' "$dir"/sanitize-"$name"-*.log || true
  return $failed
}

status=0
if [[ "$subset" == ON ]]; then
  time run_sharded "$dir/tests/digihead_loader_tests" loaders "$@" || status=1
  exit $status
fi
for binary in build-asan/tests/digihead_*_tests; do
  name=$(basename "$binary")
  [[ "$name" == digihead_widgets_tests || "$name" == digihead_loader_tests ]] && continue
  time run_sharded "$binary" "${name#digihead_}" "$@" || status=1
done
if [[ "$widgets" == ON ]]; then
  time QT_QPA_PLATFORM=offscreen run_sharded build-asan/tests/digihead_widgets_tests widgets "$@" || status=1
fi
exit $status
