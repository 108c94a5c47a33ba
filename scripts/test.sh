#!/usr/bin/env bash
# The README's test command: set up, build, and run every test (core and
# headless widget tests) with CTest, then the sanitizer subset: an
# AddressSanitizer + UBSan build of the loader and writer tests
# (scripts/sanitize.sh --ci-subset). The full sanitizer run of every test is
# too slow for CI's budget: scripts/sanitize.sh, docs/reliability.md.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh ci
ctest --preset ci -j "$(nproc)"
bash scripts/sanitize.sh --ci-subset
