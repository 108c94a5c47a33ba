#!/usr/bin/env bash
# The README's test command: set up, build, and run every test (core and
# headless widget tests) with CTest. The AddressSanitizer + UBSan run is not
# part of it (too slow for CI's budget): scripts/sanitize.sh, docs/reliability.md.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh ci
ctest --preset ci -j "$(nproc)"
